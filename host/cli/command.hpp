// The `walkreach` host CLI: one binary, one sub-command per tool, parsed by CLI11
// (libcli11-dev). A sub-command registers itself from its own source file; its body
// declares its options on the CLI11 app it is given and returns what runs once they parsed:
//
//   WALKREACH_COMMAND(table_check, "table check", "validate a table and print what it holds") {
//     auto file = std::make_shared<std::string>();
//     app.add_option("FILE", *file, "the table")->required();
//     return [file] { ... return exit code ...; };
//   }
//
// `walkreach COMMAND --help` prints the options CLI11 generates from these declarations.
// Errors have one style everywhere (docs/host.md "Command line"): a parse error or a
// cli::UsageError prints "walkreach COMMAND: what is wrong" and exits 2; any other
// exception prints "walkreach COMMAND: error: what" and exits 1.
//
// Sources with commands are compiled into the walkreach executable itself
// (target_sources(walkreach PRIVATE ...)), so static registration cannot be dropped.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace walkreach::cli {

// What a command does once its options parsed; returns the exit code.
using Run = std::function<int()>;
using DefineFn = Run (*)(CLI::App& app);

struct Command {
  const char* name;         // one or two words: "sim", "model build"
  const char* description;  // one line, shown in `walkreach --help`
  DefineFn define;
};

// Registers a command; called by WALKREACH_COMMAND at static-initialisation time.
[[nodiscard]] bool register_command(const Command& command);
const std::vector<Command>& commands();

// A usage error found after parsing (a combination CLI11 cannot express): exit 2.
struct UsageError {
  std::string message;
};

// A floating-point option whose value must be a finite number (CLI11 itself accepts
// "nan" and "inf"). Every number option of the host tools is declared through this.
CLI::Option* add_number(CLI::App& app, const std::string& name, double& value, const std::string& description);

// A 64-bit hexadecimal option (model hashes); refuses a malformed or negative value.
CLI::Option* add_hex(CLI::App& app, const std::string& name, std::uint64_t& value, const std::string& description);

}  // namespace walkreach::cli

#define WALKREACH_CONCAT_INNER(a, b) a##b
#define WALKREACH_CONCAT(a, b) WALKREACH_CONCAT_INNER(a, b)
#define WALKREACH_COMMAND(id, name, description)                                                       \
  static ::walkreach::cli::Run walkreach_command_##id(CLI::App& app);                                   \
  static const bool WALKREACH_CONCAT(walkreach_registered_, id) =                                        \
      ::walkreach::cli::register_command({name, description, &walkreach_command_##id});                  \
  static ::walkreach::cli::Run walkreach_command_##id(CLI::App& app)
