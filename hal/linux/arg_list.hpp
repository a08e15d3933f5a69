// Command-line options of the Linux programs (walkreach-controller, the virtual drives,
// test tools): one small parser instead of a strcmp chain per binary. No heap, so the
// firmware's own app can use it on the target. Options are declared up front; an unknown
// option, a missing or malformed value and an option given twice are refused with a
// one-line message naming the option.
#pragma once

#include <cstddef>

namespace walkreach::linux_support {

struct OptionSpec {
  const char* name;   // without the leading "--"
  bool takes_value;   // --name VALUE, or a flag
};

class ArgList {
 public:
  static constexpr int kMaxOptions = 32;

  ArgList(int argc, char** argv, const OptionSpec* specs, int spec_count);

  bool ok() const { return error_[0] == '\0'; }
  const char* error() const { return error_; }  // empty when ok()

  bool has(const char* name) const;
  const char* value(const char* name, const char* fallback = nullptr) const;
  // The value as a number (the whole text must parse, finite); refuses (and records the
  // error) a malformed one. Absent: `out` keeps its value and the call returns true.
  // Not [[nodiscard]]: the refusal is recorded, so a program reads every option and then
  // checks ok() once (the result is for a caller that needs it at once).
  bool number(const char* name, double& out);
  bool integer(const char* name, long& out);
  bool hex(const char* name, unsigned long long& out);
  // Refuses `name` when it is given although `applies` is false ("--name: why").
  void refuse_unless(const char* name, bool applies, const char* why);

 private:
  void fail(const char* name, const char* what);
  int find(const char* name) const;
  const OptionSpec* specs_;
  int spec_count_;
  const char* values_[kMaxOptions] = {};
  bool given_[kMaxOptions] = {};
  char error_[160] = {};
};

// Splits a comma-separated list in place; returns the number of items (at most max).
int split_list(char* list, const char** items, int max);

}  // namespace walkreach::linux_support
