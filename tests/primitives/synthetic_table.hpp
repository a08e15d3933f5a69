// A hand-made primitive table for firmware-only tests and benchmarks (no host trainer,
// no heap): 18 joints, 4+3 sources with analytic shapes, small LWLR memories. Values are
// plausible, not learned; the trained table is covered by primitives_training_test.
#pragma once

#include <cmath>
#include <cstdint>

#include "firmware/primitives/primitive_model.hpp"
#include "firmware/tables/table.hpp"

namespace walkreach::primitives::testing {

inline constexpr int kSynthJoints = 18, kSynthK1 = 4, kSynthK2 = 3, kSynthPhase = 256, kSynthPelvis = 32;
inline constexpr int kSynthMemory = 6;
inline constexpr std::uint64_t kSynthModelHash = 0x5eed5eed12345678ull;

// Writes the table into `buffer`; returns its size (0 on failure).
inline std::size_t make_synthetic_table(std::uint8_t* buffer, std::size_t capacity_bytes,
                                        std::uint64_t model_hash = kSynthModelHash) {
  constexpr double kPi = 3.14159265358979323846;
  tables::TableWriter w(buffer, capacity_bytes);
  // The writer keeps its first refusal and finish() returns it (checked at the end), so
  // the adds need no check of their own.
  const int J = kSynthK1 + kSynthK2;
  std::uint32_t header[kHdrFieldCount] = {};
  header[kHdrJoints] = kSynthJoints;
  header[kHdrSources] = J;
  header[kHdrSourcesAction1] = kSynthK1;
  header[kHdrSourcesExtra] = kSynthK2;
  header[kHdrPhaseTableSize] = kSynthPhase;
  header[kHdrPelvisProfileSize] = kSynthPelvis;
  for (int a = 0; a < 3; ++a) {
    header[kHdrLwlrCount + a] = kSynthMemory;
    header[kHdrLwlrParams + a] = a == 2 ? 2 : 1;
  }
  static_cast<void>(w.add(kSecHeader, tables::ElementType::u32, header, kHdrFieldCount));
  std::uint32_t idx[kSynthJoints];
  double lim[kSynthJoints * 3];
  for (int i = 0; i < kSynthJoints; ++i) {
    idx[i] = static_cast<std::uint32_t>(12 + i);
    lim[3 * i] = -3.0, lim[3 * i + 1] = 3.0, lim[3 * i + 2] = 4.0;
  }
  static_cast<void>(w.add(kSecJointIndex, tables::ElementType::u32, idx, kSynthJoints));
  static_cast<void>(w.add_f64(kSecJointLimits, lim, kSynthJoints * 3, 3));
  const double timing[4] = {1.6, 2.0, 0.4, 0.0};
  static_cast<void>(w.add_f64(kSecTiming, timing, 4));
  static double phase[J * kSynthPhase];
  for (int j = 0; j < J; ++j)
    for (int k = 0; k < kSynthPhase; ++k) {
      const double th = 2 * kPi * k / kSynthPhase;
      phase[j * kSynthPhase + k] = std::sin((j / 2 + 1) * th + 0.3 * j) + 0.2 * std::cos(3 * th + j);
    }
  static_cast<void>(w.add_f64(kSecPhaseTable, phase, J * kSynthPhase, kSynthPhase));
  static double delays[kSynthJoints * J], params[kSynthMemory * 2], weights[kSynthMemory * kSynthJoints * (2 + J)];
  double bw[2], prof[kSynthPelvis], yaw[kSynthPelvis];
  for (int a = 0; a < 3; ++a) {
    const int Ja = a == 0 ? kSynthK1 : J;
    for (int i = 0; i < kSynthJoints; ++i)
      for (int j = 0; j < Ja; ++j) delays[i * Ja + j] = 0.37 * i - 0.21 * j + 0.1 * a;
    static_cast<void>(w.add_f64(static_cast<std::uint16_t>(kSecDelays + a), delays, kSynthJoints * Ja, Ja));
    const int P = a == 2 ? 2 : 1;
    for (int e = 0; e < kSynthMemory; ++e) {
      params[e * P] = a == 2 ? 0.45 + 0.02 * e : (a == 0 ? 0.48 + 0.02 * e : 0.15 + 0.05 * e);
      if (P == 2) params[e * P + 1] = 0.12 + 0.03 * e;
      for (int i = 0; i < kSynthJoints; ++i) {
        double* r = &weights[(e * kSynthJoints + i) * (2 + Ja)];
        r[0] = 0.1 * std::sin(i + a) + 0.01 * e;
        r[1] = 0.05 * std::cos(i) * (a + 1);
        for (int j = 0; j < Ja; ++j) r[2 + j] = 0.04 / (1 + j) * (1 + 0.05 * e) * std::cos(i + j);
      }
    }
    static_cast<void>(w.add_f64(static_cast<std::uint16_t>(kSecLwlrParams + a), params, kSynthMemory * P, P));
    static_cast<void>(w.add_f64(static_cast<std::uint16_t>(kSecLwlrWeights + a), weights,
              kSynthMemory * kSynthJoints * (2 + Ja), kSynthJoints * (2 + Ja)));
    bw[0] = 0.05, bw[1] = 0.05;
    static_cast<void>(w.add_f64(static_cast<std::uint16_t>(kSecLwlrBandwidth + a), bw, P));
    for (int k = 0; k < kSynthPelvis; ++k) {
      const double u = double(k) / (kSynthPelvis - 1);
      prof[k] = a == 2 ? 0.0 : (a == 0 ? (1 + 0.15 * std::cos(4 * kPi * u)) / 1.6 : 2 * (1 - u) / 1.6);
      yaw[k] = 0.05 * std::cos(2 * kPi * u);
    }
    static_cast<void>(w.add_f64(static_cast<std::uint16_t>(kSecPelvisSpeed + a), prof, kSynthPelvis));
    static_cast<void>(w.add_f64(static_cast<std::uint16_t>(kSecPelvisYawRate + a), yaw, kSynthPelvis));
    double zero[kSynthPelvis] = {};
    static_cast<void>(w.add_f64(static_cast<std::uint16_t>(kSecPelvisSpeedPrev + a), zero, kSynthPelvis));
  }
  double planner[planner::kPlnFieldCount] = {};
  planner[planner::kPlnReach0] = 0.48, planner[planner::kPlnReachDepth] = 0.2, planner[planner::kPlnReachStep] = -0.1;
  planner[planner::kPlnDrawerPull] = 0.2, planner[planner::kPlnL1Nominal] = 0.53, planner[planner::kPlnL1Min] = 0.38, planner[planner::kPlnL1Max] = 0.64;
  planner[planner::kPlnL2Nominal] = 0.25, planner[planner::kPlnL2Min] = 0.08, planner[planner::kPlnL2Max] = 0.45;
  planner[planner::kPlnL1Sigma] = 0.02, planner[planner::kPlnL2Sigma] = 0.08;
  static_cast<void>(w.add_f64(kSecPlanner, planner, planner::kPlnFieldCount));
  std::size_t size = 0;
  if (w.finish(tables::TableKind::primitives, kPrimitiveTableVersion, model_hash, "synthetic test", size) !=
      tables::TableStatus::ok)
    return 0;
  return size;
}

}  // namespace walkreach::primitives::testing
