// ControllerTick/walkreach: the whole tick of the walking controller (planner step,
// synthesis run-ahead, WPG, dynamic filter, IK, odometry) over a full drawer approach
// (docs/control.md). The robot is kinematic here (measured joints = the last targets,
// feet loaded as planned), so the figures are the controller's alone. Reports the median
// (Google Benchmark) and the p99 and max of single ticks as counters, in thread CPU time
// (cpu_*: immune to preemption on a loaded machine, where a 4 ms scheduler slice shows up
// in wall time) and wall time (wall_*).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <vector>

#include <time.h>

#include "firmware/control/walking.hpp"
#include "firmware/model/model.hpp"
#include "host/demos/generator.hpp"
#include "host/model/urdf_model.hpp"
#include "host/primitives/model_check.hpp"
#include "host/primitives/training.hpp"

namespace {

using namespace walkreach;

struct Fixture {
  std::unique_ptr<model::Model> robot;
  std::vector<std::uint8_t> model_image, primitive_image;
  tables::TableView view;
  primitives::PrimitiveModel primitives;
  control::WalkingModel walking;
  control::WalkingData data;
  hal::SensorFrame sensors;
  hal::JointCommand command;
};

Fixture& fixture() {
  static std::unique_ptr<Fixture> f = [] {
    auto p = std::make_unique<Fixture>();
    demos::GeneratorOptions g;
    g.urdf = WALKREACH_SOURCE_DIR "/sim/robot/hrp2.urdf";  // ctest runs it from its build folder
    const auto trials = demos::generate_demonstrations(g);
    p->model_image = host::build_model_table(host::parse_urdf_file(g.urdf));
    p->robot = host::load_model_image(p->model_image, "hrp2");
    const primitives::ModelInfo info = primitives::read_model_table(p->model_image, "hrp2");
    const primitives::TrainResult r = primitives::train(trials, info.limits, info.hash, primitives::TrainOptions{});
    p->primitive_image = r.table;
    if (primitives::load_primitive_table(p->primitive_image.data(), p->primitive_image.size(), info.hash, p->view,
                                         p->primitives) != primitives::PrimitiveStatus::ok)
      std::abort();
    if (control::init_model(control::WalkingConfig{}, *p->robot, p->primitives, p->walking) != Status::ok) std::abort();
    return p;
  }();
  return *f;
}

void start(Fixture& f) {
  f.sensors = hal::SensorFrame{};
  f.sensors.joint_count = f.robot->n_joints;
  for (int j = 0; j < f.robot->n_joints; ++j) f.sensors.q[j] = f.walking.half_sitting[7 + j];
  f.sensors.imu.orientation_wxyz[0] = 1.0;
  f.sensors.foot_wrench[0].force[2] = f.sensors.foot_wrench[1].force[2] = 280.0;
  f.data = control::WalkingData{};
  if (control::start(f.walking, f.data, f.sensors) != Status::ok) std::abort();
  hal::Goal goal;
  goal.drawer_distance_m = 2.6, goal.object_depth_m = 0.2, goal.sequence = 1;
  if (control::submit_goal(f.walking, f.data, goal) != control::GoalRefusal::none) std::abort();
}

void step(Fixture& f) {
  benchmark::DoNotOptimize(control::tick(f.walking, f.data, f.sensors, f.command));
  for (int j = 0; j < f.robot->n_joints; ++j) f.sensors.q[j] = f.command.q_ref[j];
  const bool left = f.data.wpg_out.phase != wpg::SupportPhase::right_support;
  const bool right = f.data.wpg_out.phase != wpg::SupportPhase::left_support;
  f.sensors.foot_wrench[0].force[2] = right ? (left ? 280.0 : 560.0) : 0.0;
  f.sensors.foot_wrench[1].force[2] = left ? (right ? 280.0 : 560.0) : 0.0;
}

void ControllerTick(benchmark::State& state) {
  Fixture& f = fixture();
  start(f);
  std::vector<double> us, cpu;
  us.reserve(1 << 16);
  cpu.reserve(1 << 16);
  auto thread_cpu_us = [] {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
  };
  for (auto _ : state) {
    if (f.data.state == control::WalkState::standing && f.data.tick > 10) start(f);  // the next approach
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = thread_cpu_us();
    step(f);
    cpu.push_back(thread_cpu_us() - c0);
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());

  }
  for (auto* v : {&us, &cpu}) std::sort(v->begin(), v->end());
  if (!us.empty()) {
    state.counters["wall_median_us"] = us[us.size() / 2];
    state.counters["wall_p99_us"] = us[static_cast<std::size_t>(0.99 * (us.size() - 1))];
    state.counters["wall_max_us"] = us.back();
    state.counters["cpu_median_us"] = cpu[cpu.size() / 2];
    state.counters["cpu_p99_us"] = cpu[static_cast<std::size_t>(0.99 * (cpu.size() - 1))];
    state.counters["cpu_max_us"] = cpu.back();
  }
}
// One full approach: walk, reach, hold, return (about 3,800 ticks).
BENCHMARK(ControllerTick)->Name("ControllerTick/walkreach")->Iterations(3800)->Repetitions(3)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
