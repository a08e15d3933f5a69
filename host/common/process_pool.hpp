// Runs host jobs as separate processes, N at a time (the training loop and the evaluation,
// docs/eval.md): each job is an argv run with its stdout and stderr in a log file. Separate
// processes because a simulation run owns process-wide state (the firmware's static
// workspaces, ODE's), and a crash of one run must not take the others with it.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace walkreach::host {

struct ProcessJob {
  std::vector<std::string> argv;  // argv[0]: the executable's path
  std::string log_path;           // stdout and stderr
};

struct ProcessOutcome {
  int exit_code = -1;  // the job's exit status; -1 if it did not exit normally
  int signal = 0;      // the signal that ended it, 0 if none
  double wall_s = 0.0;
};

// Runs every job, at most `jobs` at once (>= 1), in the given order of start. `done` is
// called in this process, once per job as it ends (index into `list`). Throws
// std::runtime_error if a process cannot be started.
void run_processes(const std::vector<ProcessJob>& list, int jobs,
                   const std::function<void(std::size_t index, const ProcessOutcome&)>& done);

// The path of the running executable (/proc/self/exe), for jobs that run the CLI itself.
std::string self_executable();

// A progress line on stderr: "label [#####     ] 12/30, 1 min 05 s left", redrawn in place
// on a terminal, one line per 10 % otherwise.
class ProgressBar {
 public:
  ProgressBar(std::string label, std::size_t total);
  void update(std::size_t done);  // the estimate: elapsed / done x remaining
  void finish();

 private:
  std::string label_;
  std::size_t total_, last_decile_ = 0;
  double start_s_;
  bool tty_;
};

}  // namespace walkreach::host
