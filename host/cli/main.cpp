// walkreach: host tools (train, flash, goal, sim, model, table, ...). See `walkreach help`.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "host/cli/command.hpp"

namespace walkreach::cli {

namespace {
std::vector<Command>& registry() {
  static std::vector<Command> r;
  return r;
}
}  // namespace

bool register_command(const Command& command) {
  registry().push_back(command);
  return true;
}
const std::vector<Command>& commands() { return registry(); }

Options::Options(const Args& args, const std::vector<std::string>& flags_without_value) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.rfind("--", 0) != 0) {
      positional_.push_back(a);
      continue;
    }
    const std::string name = a.substr(2);
    bool is_flag = false;
    for (const auto& f : flags_without_value) is_flag |= (f == name);
    if (is_flag) {
      values_.emplace_back(name, "1");
    } else {
      if (i + 1 >= args.size()) throw UsageError{"option --" + name + " needs a value"};
      values_.emplace_back(name, args[++i]);
    }
  }
}
bool Options::has(const std::string& name) const {
  for (const auto& [k, v] : values_)
    if (k == name) return true;
  return false;
}
std::string Options::get(const std::string& name) const {
  for (const auto& [k, v] : values_)
    if (k == name) return v;
  throw UsageError{"missing required option --" + name};
}
std::string Options::get(const std::string& name, const std::string& fallback) const {
  return has(name) ? get(name) : fallback;
}
double Options::number(const std::string& name) const {
  const std::string v = get(name);
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !std::isfinite(x)) throw UsageError{"option --" + name + ": not a finite number: '" + v + "'"};
  return x;
}
double Options::number(const std::string& name, double fallback) const { return has(name) ? number(name) : fallback; }
void Options::only(const std::vector<std::string>& known) const {
  for (const auto& [k, v] : values_) {
    bool ok = false;
    for (const auto& n : known) ok |= (n == k);
    if (!ok) throw UsageError{"unknown option --" + k};
  }
}

}  // namespace walkreach::cli

namespace {

int print_help(FILE* out) {
  std::fprintf(out, "usage: walkreach COMMAND [ARGS]\n\ncommands:\n");
  for (const auto& c : walkreach::cli::commands()) std::fprintf(out, "  %-16s %s\n", c.name, c.usage);
  return out == stdout ? 0 : 2;
}

}  // namespace

int main(int argc, char** argv) {
  walkreach::cli::Args words(argv + 1, argv + argc);
  if (words.empty() || words[0] == "help" || words[0] == "--help" || words[0] == "-h")
    return print_help(words.empty() ? stderr : stdout);
  // Longest match: two-word commands ("model build") before one-word ones ("sim").
  const walkreach::cli::Command* found = nullptr;
  std::size_t used = 0;
  for (const auto& c : walkreach::cli::commands()) {
    const std::string name = c.name;
    const auto space = name.find(' ');
    if (space == std::string::npos) {
      if (words[0] == name && used < 1) found = &c, used = 1;
    } else if (words.size() >= 2 && words[0] == name.substr(0, space) && words[1] == name.substr(space + 1)) {
      found = &c, used = 2;
    }
  }
  if (found == nullptr) {
    std::fprintf(stderr, "walkreach: unknown command '%s'\n", words[0].c_str());
    return print_help(stderr);
  }
  try {
    return found->run(walkreach::cli::Args(words.begin() + static_cast<long>(used), words.end()));
  } catch (const walkreach::cli::UsageError& e) {
    std::fprintf(stderr, "walkreach %s: %s\nusage: walkreach %s %s\n", found->name, e.message.c_str(), found->name,
                 found->usage);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "walkreach %s: error: %s\n", found->name, e.what());
    return 1;
  }
}
