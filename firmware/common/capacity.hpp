// Fixed capacities of the walkreach firmware: every buffer in firmware/ is sized from
// these constants, and every table is validated against them before use (README
// "Firmware rules, enforced"). Changing one changes the static RAM of the controller;
// the baremetal-check build prints the firmware core's static RAM (arm-none-eabi-size).
#pragma once

#include <cstddef>
#include <cstdint>

namespace walkreach::capacity {

// ---- timing ---------------------------------------------------------------------------
inline constexpr std::uint32_t kControlPeriodUs = 5000;  // [us] 5 ms control tick (Sec. 3.4)

// ---- robot model (firmware/model) -----------------------------------------------------
inline constexpr int kMaxJoints = 32;   // actuated joints (HRP-2 has 30)
inline constexpr int kMaxBodies = kMaxJoints + 1;  // rigid bodies: one per joint + the floating base
inline constexpr int kMaxFrames = 48;   // operational frames (soles, sensors, hands, ...)

// ---- walking pattern generator (firmware/wpg) -----------------------------------------
inline constexpr int kMpcHorizon = 16;       // N samples of T = 0.1 s (Herdt et al. 2010)
inline constexpr int kMpcPreviewSteps = 2;   // footsteps placed by the QP
inline constexpr int kQpMaxVariables = 64;   // dense QP solver, any problem
inline constexpr int kQpMaxConstraints = 160;
inline constexpr int kPreviewControlSamples = 320;  // 1.6 s at 5 ms (Kajita preview)
// WPG Hessian cache (docs/wpg.md "1.1 Incremental build"): schedule phases, the 160 ticks
// of a 0.8 s step, standing and spares (0.9 KB each); jerk blocks, one per set of standing
// samples (walking, standing; 4.6 KB each). 157 KB in WpgData.
inline constexpr int kWpgHessianPhases = 168;
inline constexpr int kWpgHessianJerkBlocks = 2;

// ---- learned primitives (firmware/primitives) -----------------------------------------
inline constexpr int kMaxSources = 12;          // anechoic sources incl. the non-periodic s_0
inline constexpr int kMaxSupportVectors = 256;  // per source SVR
inline constexpr int kMaxTrainingExamples = 64; // LWLR memory
inline constexpr int kMaxTaskParameters = 8;
inline constexpr int kMaxPlannedSteps = 16;
inline constexpr int kMaxPhaseTableSize = 512;     // baked source samples per source
inline constexpr int kMaxPelvisProfileSize = 128;  // pelvis velocity / yaw-rate samples per action

// ---- tables (firmware/tables) ---------------------------------------------------------
inline constexpr std::size_t kMaxTableBytes = 256 * 1024;  // total_size bound of docs/tables.md "Layout"
inline constexpr int kMaxTableSections = 64;

// ---- CAN (firmware/canopen, hal/socketcan; docs/can.md) -------------------------------
inline constexpr int kMaxCanBuses = 4;          // drive buses: 30 drives at 200 Hz, <= 60 % load each
inline constexpr int kMaxDrivesPerBus = 16;
inline constexpr std::size_t kSignatureBytes = 64;  // Ed25519 signature appended to a flashed table
inline constexpr std::size_t kMaxFlashImageBytes = kMaxTableBytes + kSignatureBytes;

}  // namespace walkreach::capacity
