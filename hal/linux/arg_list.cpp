#include "hal/linux/arg_list.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace walkreach::linux_support {

ArgList::ArgList(int argc, char** argv, const OptionSpec* specs, int spec_count)
    : specs_(specs), spec_count_(spec_count < kMaxOptions ? spec_count : kMaxOptions) {
  for (int i = 1; i < argc && ok(); ++i) {
    const char* a = argv[i];
    if (std::strncmp(a, "--", 2) != 0) {
      std::snprintf(error_, sizeof error_, "unexpected argument '%s'", a);
      break;
    }
    const int k = find(a + 2);
    if (k < 0) {
      std::snprintf(error_, sizeof error_, "unknown option '%s'", a);
      break;
    }
    if (given_[k]) {
      fail(specs_[k].name, "given twice");
      break;
    }
    given_[k] = true;
    if (specs_[k].takes_value) {
      if (i + 1 >= argc) {
        fail(specs_[k].name, "needs a value");
        break;
      }
      values_[k] = argv[++i];
    }
  }
}

int ArgList::find(const char* name) const {
  for (int k = 0; k < spec_count_; ++k)
    if (std::strcmp(specs_[k].name, name) == 0) return k;
  return -1;
}

void ArgList::fail(const char* name, const char* what) {
  if (ok()) std::snprintf(error_, sizeof error_, "--%s: %s", name, what);
}

bool ArgList::has(const char* name) const {
  const int k = find(name);
  return k >= 0 && given_[k];
}

const char* ArgList::value(const char* name, const char* fallback) const {
  const int k = find(name);
  return k >= 0 && given_[k] && values_[k] != nullptr ? values_[k] : fallback;
}

bool ArgList::number(const char* name, double& out) {
  const char* v = value(name);
  if (v == nullptr) return true;
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(v, &end);
  if (end == v || *end != '\0' || errno != 0 || !std::isfinite(x)) {
    fail(name, "not a finite number");
    return false;
  }
  out = x;
  return true;
}

bool ArgList::integer(const char* name, long& out) {
  const char* v = value(name);
  if (v == nullptr) return true;
  char* end = nullptr;
  errno = 0;
  const long x = std::strtol(v, &end, 10);
  if (end == v || *end != '\0' || errno != 0) {
    fail(name, "not an integer");
    return false;
  }
  out = x;
  return true;
}

bool ArgList::hex(const char* name, unsigned long long& out) {
  const char* v = value(name);
  if (v == nullptr) return true;
  char* end = nullptr;
  errno = 0;
  const unsigned long long x = std::strtoull(v, &end, 16);
  if (end == v || *end != '\0' || errno != 0) {
    fail(name, "not a hexadecimal number");
    return false;
  }
  out = x;
  return true;
}

void ArgList::refuse_unless(const char* name, bool applies, const char* why) {
  if (!applies && has(name)) fail(name, why);
}

int split_list(char* list, const char** items, int max) {
  int n = 0;
  char* save = nullptr;
  for (char* tok = strtok_r(list, ",", &save); tok != nullptr && n < max; tok = strtok_r(nullptr, ",", &save))
    items[n++] = tok;
  return n;
}

}  // namespace walkreach::linux_support
