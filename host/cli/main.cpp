// walkreach: host tools (train, flash, goal, sim, model, table, ...). See `walkreach --help`
// and docs/host.md "Command line".
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <memory>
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

CLI::Option* add_number(CLI::App& app, const std::string& name, double& value, const std::string& description) {
  return app.add_option(name, value, description)
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            char* end = nullptr;
            const double x = std::strtod(text.c_str(), &end);
            if (text.empty() || *end != '\0' || !std::isfinite(x)) return "not a finite number: '" + text + "'";
            return {};
          },
          ""));
}

CLI::Option* add_hex(CLI::App& app, const std::string& name, std::uint64_t& value, const std::string& description) {
  return app
      .add_option_function<std::string>(
          name,
          [&value, name](const std::string& text) {
            char* end = nullptr;
            errno = 0;
            const unsigned long long v = std::strtoull(text.c_str(), &end, 16);
            if (text.empty() || *end != '\0' || errno != 0 || text[0] == '-')
              throw CLI::ValidationError(name, "not a 64-bit hexadecimal number: '" + text + "'");
            value = v;
          },
          description)
      ->type_name("HEX");
}

}  // namespace walkreach::cli

namespace {

using walkreach::cli::Command;
using walkreach::cli::Run;

// The groups of two-word commands ("model build"), and what they hold.
std::string group_description(const std::string& group) {
  if (group == "model") return "the robot model table (model build)";
  if (group == "table") return "any table: check it (table check)";
  if (group == "demos") return "demonstrations of the drawer task (demos generate)";
  if (group == "can") return "CAN test helpers (can test-table)";
  return group + " commands";
}

// The sub-command a parse selected: the deepest one, so "wpg table" wins over "wpg".
CLI::App* selected_leaf(CLI::App& root) {
  CLI::App* at = &root;
  for (;;) {
    const auto chosen = at->get_subcommands();
    if (chosen.empty()) return at;
    at = chosen.front();
  }
}

std::string path_of(const CLI::App* app) {
  std::string path;
  for (const CLI::App* a = app; a != nullptr && a->get_parent() != nullptr; a = a->get_parent())
    path = a->get_name() + (path.empty() ? "" : " " + path);
  return path;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App root{"walkreach: host tools of the walkreach HRP-2 controller: train the primitives, build and flash "
                "tables, send goals, run the walking pattern generator and the simulation.",
                "walkreach"};
  root.require_subcommand(1);
  root.fallthrough(false);
  // One-word commands first, so that "wpg" exists before "wpg table" hangs under it.
  std::vector<const Command*> ordered;
  for (const auto& c : walkreach::cli::commands())
    if (std::string(c.name).find(' ') == std::string::npos) ordered.push_back(&c);
  for (const auto& c : walkreach::cli::commands())
    if (std::string(c.name).find(' ') != std::string::npos) ordered.push_back(&c);

  std::map<const CLI::App*, Run> runs;
  for (const Command* c : ordered) {
    const std::string name = c->name;
    const auto space = name.find(' ');
    CLI::App* parent = &root;
    std::string leaf = name;
    if (space != std::string::npos) {
      const std::string group = name.substr(0, space);
      leaf = name.substr(space + 1);
      CLI::App* found = nullptr;
      for (CLI::App* s : root.get_subcommands([&](CLI::App* a) { return a->get_name() == group; })) found = s;
      parent = found != nullptr ? found : root.add_subcommand(group, group_description(group))->require_subcommand(1);
    }
    CLI::App* app = parent->add_subcommand(leaf, c->description);
    app->option_defaults()->always_capture_default();
    runs[app] = c->define(*app);
  }

  CLI::App* leaf = &root;
  try {
    root.parse(argc, argv);
    leaf = selected_leaf(root);
  } catch (const CLI::CallForHelp& e) {
    return root.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return root.exit(e);
  } catch (const CLI::ParseError& e) {
    leaf = selected_leaf(root);
    const std::string path = path_of(leaf);
    const std::string where = path.empty() ? "walkreach" : "walkreach " + path;
    // A word where a (sub-)command belongs: name it, rather than CLI11's "A subcommand is required".
    const int depth = path.empty() ? 0 : 1 + static_cast<int>(std::count(path.begin(), path.end(), ' '));
    if (!leaf->get_subcommands({}).empty() && runs.count(leaf) == 0 && depth + 1 < argc && argv[depth + 1][0] != '-') {
      std::fprintf(stderr, "%s: unknown command '%s'\nrun '%s --help' for the commands\n", where.c_str(),
                   argv[depth + 1], where.c_str());
      return 2;
    }
    std::fprintf(stderr, "%s: %s\nrun '%s --help' for the options\n", where.c_str(), e.what(), where.c_str());
    return 2;
  }
  const std::string path = path_of(leaf);
  const auto run = runs.find(leaf);
  if (run == runs.end()) {  // a group such as "model" with no sub-command: CLI11 already refused it
    std::fprintf(stderr, "walkreach %s: give a sub-command\n%s", path.c_str(), leaf->help().c_str());
    return 2;
  }
  try {
    return run->second();
  } catch (const walkreach::cli::UsageError& e) {
    std::fprintf(stderr, "walkreach %s: %s\nrun 'walkreach %s --help' for the options\n", path.c_str(),
                 e.message.c_str(), path.c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "walkreach %s: error: %s\n", path.c_str(), e.what());
    return 1;
  }
}
