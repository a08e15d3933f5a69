// Benchmarks of the whole-body IK (docs/ik.md "Performance"), one run:
//   IkSolve/walkreach           solve() warm-started from the previous sample's solution,
//                               dt = 5 ms, along a 5 s walking-and-reaching motion (hand
//                               tasks active in 2.5 s of it, postures off the hand-task arms)
//   IkSolve/walkreach_no_hands  the same motion without hand tasks (priority 1 + posture)
//   IkSolve/walkreach_unreachable  the hand targets 1 m away (every hand sample stalls)
//   IkLegs/walkreach            the closed-form legs alone (solve_leg, both legs)
//   IkSolve/kdl                 KDL's ChainIkSolverPos_NR_JL on both legs (BODY -> *_SOLE,
//                               kdl_parser chains), same sole targets relative to the waist,
//                               seeded with the previous sample's leg angles (eps 1e-10)
// The motion is sampled every 5 ms; the targets are forward kinematics of it. Every sample
// is solved several times from the same recorded seed; per sample the fastest run is
// kept, which removes preemption on this shared machine, and the counters give the
// median, p99 and max of those over the motion in microseconds (max_raw_us: the slowest
// single run; hands_median_us: the median over the samples with a hand task). KDL solves legs only: the CoM loop, the hands and the limits are ours alone.
#include <benchmark/benchmark.h>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <memory>
#include <vector>

#include "tests/ik/ik_fixture.hpp"
#include "tests/model/kdl_reference.hpp"

namespace {

using namespace walkreach;
using namespace walkreach::ik;
using namespace walkreach::ik::test;
using Clock = std::chrono::steady_clock;

constexpr int kSamples = 1000;  // 5 s at 5 ms
constexpr double kDt = 0.005;
constexpr double kPi = 3.14159265358979323846;

const Model& hrp2() { return model::test::hrp2_model(); }

int joint(const char* name) { return model::find_joint(hrp2(), name); }

// A walking-and-reaching motion: the base advancing at 0.3 m/s with lateral sway, the
// legs swinging with a 1.6 s gait cycle, the chest turning, both arms reaching.
ConfigVector motion(double t) {
  const Model& m = hrp2();
  ConfigVector q = m.half_sitting;
  const double w = 2 * kPi / 1.6, s = std::sin(w * t), c = std::cos(w * t);
  set_base(q, Eigen::Vector3d(0.3 * t, 0.03 * s, m.half_sitting[2] - 0.02 + 0.01 * std::sin(2 * w * t)),
           rpy(0.02 * s, 0.03 + 0.01 * c, 0.1 * std::sin(2 * kPi * t / 5)));
  const char* legs[2] = {"RLEG_JOINT", "LLEG_JOINT"};
  for (int side = 0; side < 2; ++side) {
    const double phase = side == 0 ? s : -s;
    char name[32];
    auto set = [&](int k, double delta) {
      std::snprintf(name, sizeof name, "%s%d", legs[side], k);
      q[7 + joint(name)] += delta;
    };
    set(0, 0.05 * phase);
    set(1, 0.04 * c);
    set(2, -0.25 * phase);
    set(3, 0.3 * std::max(0.0, phase));
    set(4, 0.25 * phase - 0.3 * std::max(0.0, phase) * 0.5);
    set(5, -0.04 * c);
  }
  q[7 + joint("CHEST_JOINT0")] = 0.15 * std::sin(0.8 * t);
  q[7 + joint("CHEST_JOINT1")] = 0.1 + 0.08 * std::sin(0.5 * t);
  const double reach = 0.5 * (1 - std::cos(kPi * std::min(t, 2.5) / 2.5));  // 0 -> 1 over 2.5 s
  const char* arms[2] = {"RARM_JOINT", "LARM_JOINT"};
  for (int side = 0; side < 2; ++side) {
    const double sign = side == 0 ? -1.0 : 1.0;
    char name[32];
    auto set = [&](int k, double delta) {
      std::snprintf(name, sizeof name, "%s%d", arms[side], k);
      q[7 + joint(name)] += delta;
    };
    set(0, -0.9 * reach + 0.1 * std::sin(1.3 * t + side));
    set(1, sign * 0.15 * reach);
    set(2, 0.2 * std::sin(0.9 * t + side));
    set(3, -0.4 * reach + 0.1 * std::sin(1.7 * t));
    set(4, 0.2 * std::sin(1.1 * t));
    set(5, 0.2 * reach * std::sin(0.7 * t + side));
  }
  return q;
}

struct Sequence {
  std::vector<std::unique_ptr<Generated>> samples;  // targets
  std::vector<ConfigVector> solution;               // solve() of each sample, in order
  std::vector<std::vector<double>> posture;
};

// kind 0: no hand task, 1: hand tasks as described, 2: the same hand targets 1 m away
// (unreachable: every hand sample ends hand_not_converged, the costliest solves).
const Sequence& sequence(int kind) {
  static Sequence seq[3];
  const bool hands = kind > 0;
  Sequence& s = seq[kind];
  if (!s.samples.empty()) return s;
  const Model& m = hrp2();
  const IkModel& ik = hrp2_ik();
  auto d = std::make_unique<IkData>();
  ConfigVector q = motion(0.0);
  for (int k = 0; k < kSamples; ++k) {
    const double t = k * kDt;
    auto g = std::make_unique<Generated>();
    fill_targets(m, ik, motion(t), false, *g);
    g->targets.right_hand_active = hands && t >= 1.0 && t < 3.0;
    g->targets.left_hand_active = hands && t >= 2.0 && t < 3.5;
    // Posture: the motion's joints, the arms 0.15 rad off (the hand tasks must override it).
    for (int side = 0; side < 2; ++side)
      for (int j : ik.arm[side].joint) g->posture[j] += 0.15;
    g->targets.posture = g->posture;
    if (kind == 2) {
      g->targets.right_hand += Eigen::Vector3d(1.0, -0.5, 0.0);
      g->targets.left_hand += Eigen::Vector3d(1.0, 0.5, 0.0);
    }
    // An inexact solve is a sample too (kind 2 puts the hands out of reach); a refusal is a bug.
    const IkStatus st = solve(ik, *d, g->targets, q, kDt, q);
    if (st == IkStatus::invalid_input || st == IkStatus::invalid_model) std::abort();
    s.solution.push_back(q);
    s.samples.push_back(std::move(g));
  }
  return s;
}

void report(benchmark::State& state, std::vector<double> best, double raw_max) {
  std::sort(best.begin(), best.end());
  state.counters["median_us"] = best[best.size() / 2];
  state.counters["p99_us"] = best[static_cast<size_t>(0.99 * (best.size() - 1))];
  state.counters["max_us"] = best.back();
  state.counters["max_raw_us"] = raw_max;
}

void walkreach_sequence(benchmark::State& state, int kind) {
  const Sequence& s = sequence(kind);
  const IkModel& ik = hrp2_ik();
  static IkData d;
  std::vector<double> best(kSamples - 1, 1e30);
  double raw_max = 0.0;
  int iterations_max = 0, com_iterations_max = 0, not_ok = 0;
  size_t i = 0;
  ConfigVector q;
  for (auto _ : state) {
    const int k = 1 + static_cast<int>(i % (kSamples - 1));
    const auto t0 = Clock::now();
    const IkStatus st = solve(ik, d, s.samples[k]->targets, s.solution[k - 1], kDt, q);
    const auto t1 = Clock::now();
    benchmark::DoNotOptimize(q);
    const double sec = std::chrono::duration<double>(t1 - t0).count();
    state.SetIterationTime(sec);
    best[k - 1] = std::min(best[k - 1], 1e6 * sec);
    raw_max = std::max(raw_max, 1e6 * sec);
    iterations_max = std::max(iterations_max, d.iterations);
    com_iterations_max = std::max(com_iterations_max, d.com_iterations);
    if (st != IkStatus::ok) ++not_ok;
    ++i;
  }
  std::vector<double> with_hands;
  for (int k = 1; k < kSamples; ++k)
    if (s.samples[k]->targets.right_hand_active || s.samples[k]->targets.left_hand_active)
      with_hands.push_back(best[k - 1]);
  if (!with_hands.empty()) {
    std::sort(with_hands.begin(), with_hands.end());
    state.counters["hands_median_us"] = with_hands[with_hands.size() / 2];
  }
  report(state, best, raw_max);
  state.counters["iterations_max"] = iterations_max;
  state.counters["com_iterations_max"] = com_iterations_max;
  state.counters["not_ok"] = not_ok;
}
void WalkreachSolve(benchmark::State& state) { walkreach_sequence(state, 1); }
void WalkreachSolveNoHands(benchmark::State& state) { walkreach_sequence(state, 0); }
void WalkreachSolveUnreachable(benchmark::State& state) { walkreach_sequence(state, 2); }

struct KdlLegs {
  KDL::Chain chain[2];
  KDL::JntArray lower[2], upper[2];
  std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk[2];
  std::unique_ptr<KDL::ChainIkSolverVel_pinv> vel[2];
  std::unique_ptr<KDL::ChainIkSolverPos_NR_JL> nr[2];
  std::vector<KDL::Frame> target[2];   // sole in BODY, per sample
  std::vector<KDL::JntArray> seed[2];  // previous sample's leg angles
};

KdlLegs& kdl_legs() {
  static KdlLegs legs;
  if (legs.nr[0]) return legs;
  const Model& m = hrp2();
  const IkModel& ik = hrp2_ik();
  const Sequence& s = sequence(0);
  const auto urdf = urdf::parseURDFFile(model::test::hrp2_urdf_path());
  KDL::Tree tree;
  kdl_parser::treeFromUrdfModel(*urdf, tree);
  const char* tips[2] = {"RLEG_SOLE", "LLEG_SOLE"};
  auto md = std::make_unique<model::Data>();
  for (int side = 0; side < 2; ++side) {
    tree.getChain("BODY", tips[side], legs.chain[side]);
    legs.lower[side].resize(kLegJoints);
    legs.upper[side].resize(kLegJoints);
    for (int k = 0; k < kLegJoints; ++k) {
      legs.lower[side](k) = m.lower_limit[ik.leg[side].joint[k]];
      legs.upper[side](k) = m.upper_limit[ik.leg[side].joint[k]];
    }
    legs.fk[side] = std::make_unique<KDL::ChainFkSolverPos_recursive>(legs.chain[side]);
    legs.vel[side] = std::make_unique<KDL::ChainIkSolverVel_pinv>(legs.chain[side]);
    legs.nr[side] = std::make_unique<KDL::ChainIkSolverPos_NR_JL>(legs.chain[side], legs.lower[side], legs.upper[side],
                                                                 *legs.fk[side], *legs.vel[side], 500, 1e-10);
    for (int k = 0; k < kSamples; ++k) {
      const ConfigVector& q = s.solution[k];
      const FramePose sole = frame_pose(m, *md, q, ik.leg[side].sole_frame);
      const Eigen::Matrix3d Rw = model::base_rotation(q);
      const Eigen::Vector3d p = Rw.transpose() * (sole.p - q.head<3>());
      const Eigen::Matrix3d R = Rw.transpose() * sole.R;
      legs.target[side].emplace_back(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                                                   R(2, 1), R(2, 2)),
                                     KDL::Vector(p.x(), p.y(), p.z()));
      KDL::JntArray seed(kLegJoints);
      const ConfigVector& prev = s.solution[std::max(k - 1, 0)];
      for (int j = 0; j < kLegJoints; ++j) seed(j) = prev[7 + ik.leg[side].joint[j]];
      legs.seed[side].push_back(seed);
    }
  }
  return legs;
}

void KdlSolve(benchmark::State& state) {
  KdlLegs& legs = kdl_legs();
  std::vector<double> best(kSamples - 1, 1e30);
  double raw_max = 0.0;
  int failures = 0;
  size_t i = 0;
  KDL::JntArray out[2] = {KDL::JntArray(kLegJoints), KDL::JntArray(kLegJoints)};
  for (auto _ : state) {
    const int k = 1 + static_cast<int>(i % (kSamples - 1));
    const auto t0 = Clock::now();
    const int r0 = legs.nr[0]->CartToJnt(legs.seed[0][k], legs.target[0][k], out[0]);
    const int r1 = legs.nr[1]->CartToJnt(legs.seed[1][k], legs.target[1][k], out[1]);
    const auto t1 = Clock::now();
    benchmark::DoNotOptimize(out);
    const double sec = std::chrono::duration<double>(t1 - t0).count();
    state.SetIterationTime(sec);
    best[k - 1] = std::min(best[k - 1], 1e6 * sec);
    raw_max = std::max(raw_max, 1e6 * sec);
    if (r0 < 0 || r1 < 0) ++failures;
    ++i;
  }
  report(state, best, raw_max);
  state.counters["failures"] = failures;
}

// The closed-form legs alone (solve_leg, both legs) on the same targets and waist poses.
void LegsSolve(benchmark::State& state) {
  const Sequence& s = sequence(0);
  const IkModel& ik = hrp2_ik();
  std::vector<double> best(kSamples, 1e30);
  double raw_max = 0.0;
  size_t i = 0;
  double q[2][kLegJoints];
  for (auto _ : state) {
    const int k = static_cast<int>(i % kSamples);
    const ConfigVector& w = s.solution[k];
    const Eigen::Matrix3d Rw = model::base_rotation(w);
    const auto t0 = Clock::now();
    const bool right_reached = solve_leg(ik, kRight, w.head<3>(), Rw, s.samples[k]->targets.right_sole, q[0]);
    const bool left_reached = solve_leg(ik, kLeft, w.head<3>(), Rw, s.samples[k]->targets.left_sole, q[1]);
    const auto t1 = Clock::now();
    benchmark::DoNotOptimize(right_reached);
    benchmark::DoNotOptimize(left_reached);
    benchmark::DoNotOptimize(q);
    const double sec = std::chrono::duration<double>(t1 - t0).count();
    state.SetIterationTime(sec);
    best[k] = std::min(best[k], 1e6 * sec);
    raw_max = std::max(raw_max, 1e6 * sec);
    ++i;
  }
  report(state, best, raw_max);
}

}  // namespace

BENCHMARK(LegsSolve)->Name("IkLegs/walkreach")->UseManualTime()->Iterations(5 * kSamples);
BENCHMARK(WalkreachSolve)->Name("IkSolve/walkreach")->UseManualTime()->Iterations(5 * (kSamples - 1));
BENCHMARK(WalkreachSolveNoHands)->Name("IkSolve/walkreach_no_hands")->UseManualTime()->Iterations(5 * (kSamples - 1));
BENCHMARK(WalkreachSolveUnreachable)
    ->Name("IkSolve/walkreach_unreachable")
    ->UseManualTime()
    ->Iterations(5 * (kSamples - 1));
BENCHMARK(KdlSolve)->Name("IkSolve/kdl")->UseManualTime()->Iterations(5 * (kSamples - 1));

BENCHMARK_MAIN();
