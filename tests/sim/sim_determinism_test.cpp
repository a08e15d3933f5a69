// Lockstep determinism: two runs with identical inputs write byte-identical logs (every
// value printed with 17 significant digits, so equal text means equal doubles).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "host/sim/sim_run.hpp"
#include "sim/hrp2.hpp"

namespace walkreach::host {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(SimDeterminism, identical_runs_give_identical_logs) {
  std::string logs[2], frames[2];
  for (int run = 0; run < 2; ++run) {
    RunConfig rc;
    rc.sim = sim::hrp2_config();
    rc.motion = Motion::weight_shift;
    rc.duration_s = 2.5;
    rc.push.time_s = 1.5;
    rc.push.force = Eigen::Vector3d(30.0, 10.0, 0.0);
    rc.out_dir = ::testing::TempDir() + "sim_determinism_" + std::to_string(run);
    const RunResult r = run_simulation(rc);
    logs[run] = slurp(r.log_path);
    frames[run] = slurp(r.frames_path);
  }
  ASSERT_GT(logs[0].size(), 100000u);
  EXPECT_TRUE(logs[0] == logs[1]) << "logs differ";
  EXPECT_TRUE(frames[0] == frames[1]) << "frames differ";
}

}  // namespace
}  // namespace walkreach::host
