#include "host/common/process_pool.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cerrno>
#include <cstring>
#include <map>
#include <stdexcept>

extern char** environ;

namespace walkreach::host {

namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

pid_t start(const ProcessJob& job) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, job.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  std::vector<char*> argv;
  for (const std::string& a : job.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + job.argv[0] + ": " + std::strerror(rc));
  return pid;
}

}  // namespace

void run_processes(const std::vector<ProcessJob>& list, int jobs,
                   const std::function<void(std::size_t, const ProcessOutcome&)>& done) {
  if (jobs < 1) jobs = 1;
  std::map<pid_t, std::pair<std::size_t, double>> running;  // pid -> (index, start time)
  std::size_t next = 0;
  try {
    while (next < list.size() || !running.empty()) {
      while (next < list.size() && static_cast<int>(running.size()) < jobs) {
        running[start(list[next])] = {next, now_s()};
        ++next;
      }
      int status = 0;
      const pid_t pid = ::waitpid(-1, &status, 0);
      if (pid < 0 && errno == EINTR) continue;
      if (pid < 0) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
      const auto it = running.find(pid);
      if (it == running.end()) continue;  // not one of ours
      ProcessOutcome out;
      out.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      out.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
      out.wall_s = now_s() - it->second.second;
      const std::size_t index = it->second.first;
      running.erase(it);
      if (done) done(index, out);
    }
  } catch (...) {
    // a job that cannot start or a callback that throws: the jobs still running are
    // waited for (their results are not reported), then the error goes on
    for (const auto& [pid, job] : running) {
      int status = 0;
      while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
    }
    throw;
  }
}

std::string self_executable() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) throw std::runtime_error("cannot read /proc/self/exe");
  buf[n] = '\0';
  return buf;
}

ProgressBar::ProgressBar(std::string label, std::size_t total)
    : label_(std::move(label)), total_(total), start_s_(now_s()), tty_(::isatty(2) != 0) {}

void ProgressBar::update(std::size_t done) {
  const double elapsed = now_s() - start_s_;
  const double left = done > 0 && done <= total_ ? elapsed / static_cast<double>(done) * static_cast<double>(total_ - done) : 0.0;
  const int width = 24;
  const int fill = total_ > 0 ? static_cast<int>(width * done / total_) : width;
  char eta[48];
  if (done == 0) std::snprintf(eta, sizeof eta, "estimating");
  else std::snprintf(eta, sizeof eta, "%d min %02d s left", static_cast<int>(left) / 60, static_cast<int>(left) % 60);
  const std::size_t decile = total_ > 0 ? 10 * done / total_ : 10;
  if (!tty_ && decile == last_decile_ && done != total_) return;
  last_decile_ = decile;
  std::fprintf(stderr, "%s%s [%s%s] %zu/%zu, %s%s", tty_ ? "\r" : "", label_.c_str(), std::string(fill, '#').c_str(),
               std::string(width - fill, ' ').c_str(), done, total_, eta, tty_ ? "  " : "\n");
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (tty_) std::fprintf(stderr, "\n");
  std::fprintf(stderr, "%s: %zu done in %.1f s\n", label_.c_str(), total_, now_s() - start_s_);
}

}  // namespace walkreach::host
