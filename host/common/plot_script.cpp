#include "host/common/plot_script.hpp"

#include <cstdio>
#include <cstdlib>

#ifndef WALKREACH_SOURCE_DIR
#error "WALKREACH_SOURCE_DIR must be defined (host/CMakeLists.txt)"
#endif

namespace walkreach::host {

namespace {

// A shell word: single-quoted, with embedded single quotes closed and escaped.
std::string quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

bool imports_matplotlib(const char* python) {
  const std::string cmd = std::string(python) + " -c 'import matplotlib' > /dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

}  // namespace

const char* name(PlotResult result) {
  switch (result) {
    case PlotResult::written: return "written";
    case PlotResult::no_python: return "no_python";
    case PlotResult::failed: return "failed";
  }
  return "unknown";
}

const std::string& plot_python() {
  static const std::string python = imports_matplotlib("/usr/bin/python3") ? "/usr/bin/python3"
                                    : imports_matplotlib("python3")        ? "python3"
                                                                           : "";
  return python;
}

PlotResult run_plot_script(const std::string& script, const std::string& dir, bool quiet) {
  const std::string& python = plot_python();
  if (python.empty()) return PlotResult::no_python;
  const std::string cmd = python + " " + quoted(std::string(WALKREACH_SOURCE_DIR) + "/" + script) + " " + quoted(dir) +
                          (quiet ? " > /dev/null" : "");
  std::fflush(stdout);
  return std::system(cmd.c_str()) == 0 ? PlotResult::written : PlotResult::failed;
}

}  // namespace walkreach::host
