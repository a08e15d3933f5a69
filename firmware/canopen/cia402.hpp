// CiA 402 (IEC 61800-7-201) drive state machine: statusword decoding by masks, the master's
// controlword sequence towards a wanted state, and the drive-side transitions (for the
// virtual drives). Pure and table-driven; transition numbers are the standard's (Fig. 18 of
// IEC 61800-7-201 / CiA 402-2 "Finite state automaton").
//
//   Start -0-> Not ready to switch on -1-> Switch on disabled -2-> Ready to switch on
//   -3-> Switched on -4-> Operation enabled; 5: OE->SO; 6: SO->RTSO; 7: RTSO->SOD;
//   8: OE->RTSO; 9: OE->SOD; 10: SO->SOD; 11: OE->Quick stop active; 12: QSA->SOD;
//   13: any -> Fault reaction active; 14: FRA -> Fault; 15: Fault -> SOD (fault reset);
//   16: QSA -> OE.
#pragma once

#include <cstdint>

namespace walkreach::canopen {

// Objects, named by index.
inline constexpr std::uint16_t x6040_controlword = 0x6040;
inline constexpr std::uint16_t x6041_statusword = 0x6041;
inline constexpr std::uint16_t x6060_modes_of_operation = 0x6060;
inline constexpr std::uint16_t x6064_position_actual = 0x6064;
inline constexpr std::uint16_t x6076_rated_torque = 0x6076;
inline constexpr std::uint16_t x6077_torque_actual = 0x6077;
inline constexpr std::uint16_t x607a_target_position = 0x607A;
inline constexpr std::int8_t kModeCyclicSynchronousPosition = 8;  // 0x6060 value

enum class Cia402State : std::uint8_t {
  not_ready_to_switch_on = 0,
  switch_on_disabled = 1,
  ready_to_switch_on = 2,
  switched_on = 3,
  operation_enabled = 4,
  quick_stop_active = 5,
  fault_reaction_active = 6,
  fault = 7,
  unknown = 8,  // statusword matches no state pattern
};
const char* name(Cia402State s);

// Statusword bits (0x6041).
namespace statusword {
inline constexpr std::uint16_t kReadyToSwitchOn = 1u << 0;
inline constexpr std::uint16_t kSwitchedOn = 1u << 1;
inline constexpr std::uint16_t kOperationEnabled = 1u << 2;
inline constexpr std::uint16_t kFault = 1u << 3;
inline constexpr std::uint16_t kVoltageEnabled = 1u << 4;
inline constexpr std::uint16_t kQuickStop = 1u << 5;  // 0: quick stop active
inline constexpr std::uint16_t kSwitchOnDisabled = 1u << 6;
inline constexpr std::uint16_t kWarning = 1u << 7;
inline constexpr std::uint16_t kRemote = 1u << 9;
inline constexpr std::uint16_t kTargetReached = 1u << 10;
inline constexpr std::uint16_t kCspFollowsTarget = 1u << 12;  // CSP: drive follows the command value
}  // namespace statusword

// Controlword commands (0x6040), bits 7, 3, 2, 1, 0.
namespace controlword {
inline constexpr std::uint16_t kShutdown = 0x0006;           // transitions 2, 6, 8
inline constexpr std::uint16_t kSwitchOn = 0x0007;           // transition 3 (and 5: disable operation)
inline constexpr std::uint16_t kEnableOperation = 0x000F;    // transitions 4, 16 (3+4 from RTSO)
inline constexpr std::uint16_t kDisableVoltage = 0x0000;     // transitions 7, 9, 10, 12
inline constexpr std::uint16_t kQuickStop = 0x0002;          // transitions 7, 10, 11
inline constexpr std::uint16_t kFaultReset = 0x0080;         // transition 15, on the rising edge of bit 7
}  // namespace controlword

// Decodes a statusword with the masks of the standard (x = don't care):
//   xxxx xxxx x0xx 0000 not ready to switch on     xxxx xxxx x1xx 0000 switch on disabled
//   xxxx xxxx x01x 0001 ready to switch on         xxxx xxxx x01x 0011 switched on
//   xxxx xxxx x01x 0111 operation enabled          xxxx xxxx x00x 0111 quick stop active
//   xxxx xxxx x0xx 1111 fault reaction active      xxxx xxxx x0xx 1000 fault
Cia402State decode_statusword(std::uint16_t statusword);

// What the master wants from a drive.
enum class Cia402Goal : std::uint8_t {
  switch_on_disabled = 0,  // power stage off
  switched_on = 1,         // power on, no motion (hold brakes / zero torque)
  operation_enabled = 2,   // following the target position
  quick_stop = 3,
};
const char* name(Cia402Goal g);

// One master step: the controlword to send and the transition it requests (0: none, the
// drive is already where it should be or moves on its own).
struct Cia402Step {
  std::uint16_t controlword = 0;
  std::uint8_t transition = 0;
};

// Table-driven: (current state, goal) -> controlword. A fault is left only when
// `fault_reset` is set; the reset bit is a rising edge, so after a controlword that had bit 7
// set the step sends 0x0000 first. `previous_controlword` is what was sent last.
Cia402Step master_step(Cia402State current, Cia402Goal goal, bool fault_reset, std::uint16_t previous_controlword);

// Drive side: the state after receiving `controlword` (with the previous one, for the fault
// reset edge), and the transition taken (0: none). `fault_event` forces 13 (then 14 on the
// next call: fault reaction completes at once in the virtual drives).
Cia402State device_step(Cia402State current, std::uint16_t controlword, std::uint16_t previous_controlword,
                        bool fault_event, std::uint8_t& transition);

// The statusword a drive in `state` reports (bits 0-6 per the table above, voltage enabled
// when powered, remote, CSP following-target in operation enabled).
std::uint16_t encode_statusword(Cia402State state);

}  // namespace walkreach::canopen
