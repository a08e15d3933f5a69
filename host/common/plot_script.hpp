// Runs one of the repository's plot scripts (Python with matplotlib) on a tool's output
// directory: the one place that finds the interpreter and builds the command line, for
// `walkreach sim`, `wpg`, `plan` and `train --plots` (docs/host.md "Plots").
#pragma once

#include <string>

namespace walkreach::host {

enum class [[nodiscard]] PlotResult {
  written,    // the script ran and exited 0
  no_python,  // no python3 that imports matplotlib (toolchain/install-deps.sh installs one)
  failed,     // the script ran and failed; its own message went to stderr
};
const char* name(PlotResult result);

// The interpreter: Debian's /usr/bin/python3 (it has python3-matplotlib) if it imports
// matplotlib, else the python3 on PATH if that does, else "" (a pyenv or venv python3
// earlier on PATH may lack matplotlib).
const std::string& plot_python();

// Runs `python3 SOURCE_DIR/script dir` (script relative to the source tree, e.g.
// "host/sim/plot_sim.py"); stdout of the script is kept unless `quiet`.
PlotResult run_plot_script(const std::string& script, const std::string& dir, bool quiet = false);

}  // namespace walkreach::host
