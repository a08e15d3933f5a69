// The `walkreach` host CLI: one binary, one subcommand per tool. A subcommand registers
// itself from its own source file:
//
//   WALKREACH_COMMAND(table_check, "table check", "FILE  validate a table and print what it holds") {
//     ... return exit code ...   // args: the words after the command name
//   }
//
// Sources with commands are compiled into the walkreach executable itself
// (target_sources(walkreach PRIVATE ...)), so static registration cannot be dropped.
#pragma once

#include <string>
#include <vector>

namespace walkreach::cli {

using Args = std::vector<std::string>;
using CommandFn = int (*)(const Args& args);

struct Command {
  const char* name;   // one or two words: "sim", "model build"
  const char* usage;  // argument synopsis and one line of help
  CommandFn run;
};

// Registers a command; called by WALKREACH_COMMAND at static-initialisation time.
bool register_command(const Command& command);
const std::vector<Command>& commands();

// Helpers for option parsing: `--name value` pairs and flags. Throw UsageError.
struct UsageError {
  std::string message;
};
class Options {
 public:
  Options(const Args& args, const std::vector<std::string>& flags_without_value = {});
  bool has(const std::string& name) const;
  std::string get(const std::string& name) const;  // required
  std::string get(const std::string& name, const std::string& fallback) const;
  double number(const std::string& name) const;    // required, finite
  double number(const std::string& name, double fallback) const;
  const std::vector<std::string>& positional() const { return positional_; }
  // Throws UsageError naming the first option not in `known`.
  void only(const std::vector<std::string>& known) const;

 private:
  std::vector<std::pair<std::string, std::string>> values_;
  std::vector<std::string> positional_;
};

}  // namespace walkreach::cli

#define WALKREACH_CONCAT_INNER(a, b) a##b
#define WALKREACH_CONCAT(a, b) WALKREACH_CONCAT_INNER(a, b)
#define WALKREACH_COMMAND(id, name, usage)                                                             \
  static int walkreach_command_##id(const ::walkreach::cli::Args& args);                              \
  static const bool WALKREACH_CONCAT(walkreach_registered_, id) =                                      \
      ::walkreach::cli::register_command({name, usage, &walkreach_command_##id});                      \
  static int walkreach_command_##id(const ::walkreach::cli::Args& args)
