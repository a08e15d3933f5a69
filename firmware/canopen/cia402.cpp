#include "firmware/canopen/cia402.hpp"

namespace walkreach::canopen {
namespace {

struct StatusPattern {
  std::uint16_t mask;
  std::uint16_t value;
  Cia402State state;
};

// IEC 61800-7-201 Table 30 ("State coding"), bits 6, 5, 3, 2, 1, 0.
constexpr StatusPattern kStatusPatterns[] = {
    {0x004F, 0x0000, Cia402State::not_ready_to_switch_on},
    {0x004F, 0x0040, Cia402State::switch_on_disabled},
    {0x006F, 0x0021, Cia402State::ready_to_switch_on},
    {0x006F, 0x0023, Cia402State::switched_on},
    {0x006F, 0x0027, Cia402State::operation_enabled},
    {0x006F, 0x0007, Cia402State::quick_stop_active},
    {0x004F, 0x000F, Cia402State::fault_reaction_active},
    {0x004F, 0x0008, Cia402State::fault},
};

constexpr int kStates = 8;
constexpr int kGoals = 4;

// Master table: rows = current state, columns = goal (switch_on_disabled, switched_on,
// operation_enabled, quick_stop). Fault rows are handled separately (reset edge).
constexpr Cia402Step kMasterTable[kStates][kGoals] = {
    // not ready to switch on: the drive leaves it by itself (1)
    {{controlword::kDisableVoltage, 0}, {controlword::kDisableVoltage, 0},
     {controlword::kDisableVoltage, 0}, {controlword::kDisableVoltage, 0}},
    // switch on disabled
    {{controlword::kDisableVoltage, 0}, {controlword::kShutdown, 2},
     {controlword::kShutdown, 2}, {controlword::kDisableVoltage, 0}},
    // ready to switch on
    {{controlword::kDisableVoltage, 7}, {controlword::kSwitchOn, 3},
     {controlword::kSwitchOn, 3}, {controlword::kQuickStop, 7}},
    // switched on
    {{controlword::kDisableVoltage, 10}, {controlword::kSwitchOn, 0},
     {controlword::kEnableOperation, 4}, {controlword::kQuickStop, 10}},
    // operation enabled
    {{controlword::kDisableVoltage, 9}, {controlword::kSwitchOn, 5},
     {controlword::kEnableOperation, 0}, {controlword::kQuickStop, 11}},
    // quick stop active
    {{controlword::kDisableVoltage, 12}, {controlword::kDisableVoltage, 12},
     {controlword::kEnableOperation, 16}, {controlword::kQuickStop, 0}},
    // fault reaction active: the drive moves on by itself (14)
    {{controlword::kDisableVoltage, 0}, {controlword::kDisableVoltage, 0},
     {controlword::kDisableVoltage, 0}, {controlword::kDisableVoltage, 0}},
    // fault: see master_step
    {{controlword::kDisableVoltage, 0}, {controlword::kDisableVoltage, 0},
     {controlword::kDisableVoltage, 0}, {controlword::kDisableVoltage, 0}},
};

// Drive-side commands, decoded from controlword bits 7, 3, 2, 1, 0 (Table 28).
enum class Command : std::uint8_t { shutdown, switch_on, enable_operation, disable_voltage, quick_stop, none };

Command decode_command(std::uint16_t cw) {
  if ((cw & 0x0082) == 0x0000) return Command::disable_voltage;  // 0xxx xx0x
  if ((cw & 0x0086) == 0x0002) return Command::quick_stop;       // 0xxx x01x
  if ((cw & 0x0087) == 0x0006) return Command::shutdown;         // 0xxx x110
  if ((cw & 0x008F) == 0x0007) return Command::switch_on;        // 0xxx 0111 (also disable operation)
  if ((cw & 0x008F) == 0x000F) return Command::enable_operation; // 0xxx 1111 (also switch on + enable)
  return Command::none;                                           // bit 7 set: fault reset handled apart
}

}  // namespace

const char* name(Cia402State s) {
  switch (s) {
    case Cia402State::not_ready_to_switch_on: return "not_ready_to_switch_on";
    case Cia402State::switch_on_disabled: return "switch_on_disabled";
    case Cia402State::ready_to_switch_on: return "ready_to_switch_on";
    case Cia402State::switched_on: return "switched_on";
    case Cia402State::operation_enabled: return "operation_enabled";
    case Cia402State::quick_stop_active: return "quick_stop_active";
    case Cia402State::fault_reaction_active: return "fault_reaction_active";
    case Cia402State::fault: return "fault";
    case Cia402State::unknown: return "unknown";
  }
  return "unknown";
}

const char* name(Cia402Goal g) {
  switch (g) {
    case Cia402Goal::switch_on_disabled: return "switch_on_disabled";
    case Cia402Goal::switched_on: return "switched_on";
    case Cia402Goal::operation_enabled: return "operation_enabled";
    case Cia402Goal::quick_stop: return "quick_stop";
  }
  return "unknown";
}

Cia402State decode_statusword(std::uint16_t sw) {
  for (const StatusPattern& p : kStatusPatterns)
    if ((sw & p.mask) == p.value) return p.state;
  return Cia402State::unknown;
}

Cia402Step master_step(Cia402State current, Cia402Goal goal, bool fault_reset, std::uint16_t previous_controlword) {
  const int g = static_cast<int>(goal);
  if (g < 0 || g >= kGoals) return {controlword::kDisableVoltage, 0};
  if (current == Cia402State::fault) {
    if (!fault_reset) return {controlword::kDisableVoltage, 0};
    // 15 needs a 0 -> 1 edge of bit 7.
    if (previous_controlword & controlword::kFaultReset) return {controlword::kDisableVoltage, 0};
    return {controlword::kFaultReset, 15};
  }
  const int s = static_cast<int>(current);
  if (s < 0 || s >= kStates) return {controlword::kDisableVoltage, 0};  // unknown: safest command
  return kMasterTable[s][g];
}

Cia402State device_step(Cia402State s, std::uint16_t cw, std::uint16_t previous_cw, bool fault_event,
                        std::uint8_t& transition) {
  transition = 0;
  if (s == Cia402State::fault_reaction_active) {
    transition = 14;
    return Cia402State::fault;
  }
  if (fault_event && s != Cia402State::fault) {
    transition = 13;
    return Cia402State::fault_reaction_active;
  }
  if (s == Cia402State::not_ready_to_switch_on) {
    transition = 1;
    return Cia402State::switch_on_disabled;
  }
  if (s == Cia402State::fault) {
    if ((cw & controlword::kFaultReset) && !(previous_cw & controlword::kFaultReset)) {
      transition = 15;
      return Cia402State::switch_on_disabled;
    }
    return s;
  }
  const Command c = decode_command(cw);
  switch (s) {
    case Cia402State::switch_on_disabled:
      if (c == Command::shutdown) return transition = 2, Cia402State::ready_to_switch_on;
      return s;
    case Cia402State::ready_to_switch_on:
      if (c == Command::switch_on || c == Command::enable_operation)
        return transition = 3, Cia402State::switched_on;
      if (c == Command::disable_voltage || c == Command::quick_stop)
        return transition = 7, Cia402State::switch_on_disabled;
      return s;
    case Cia402State::switched_on:
      if (c == Command::enable_operation) return transition = 4, Cia402State::operation_enabled;
      if (c == Command::shutdown) return transition = 6, Cia402State::ready_to_switch_on;
      if (c == Command::disable_voltage || c == Command::quick_stop)
        return transition = 10, Cia402State::switch_on_disabled;
      return s;
    case Cia402State::operation_enabled:
      if (c == Command::switch_on) return transition = 5, Cia402State::switched_on;
      if (c == Command::shutdown) return transition = 8, Cia402State::ready_to_switch_on;
      if (c == Command::disable_voltage) return transition = 9, Cia402State::switch_on_disabled;
      if (c == Command::quick_stop) return transition = 11, Cia402State::quick_stop_active;
      return s;
    case Cia402State::quick_stop_active:
      if (c == Command::disable_voltage) return transition = 12, Cia402State::switch_on_disabled;
      if (c == Command::enable_operation) return transition = 16, Cia402State::operation_enabled;
      return s;
    default:
      return s;
  }
}

std::uint16_t encode_statusword(Cia402State state) {
  using namespace statusword;
  switch (state) {
    case Cia402State::not_ready_to_switch_on: return kRemote;
    case Cia402State::switch_on_disabled: return kSwitchOnDisabled | kRemote;
    case Cia402State::ready_to_switch_on: return kReadyToSwitchOn | kQuickStop | kVoltageEnabled | kRemote;
    case Cia402State::switched_on:
      return kReadyToSwitchOn | kSwitchedOn | kQuickStop | kVoltageEnabled | kRemote;
    case Cia402State::operation_enabled:
      return kReadyToSwitchOn | kSwitchedOn | kOperationEnabled | kQuickStop | kVoltageEnabled | kRemote |
             kCspFollowsTarget;
    case Cia402State::quick_stop_active:
      return kReadyToSwitchOn | kSwitchedOn | kOperationEnabled | kVoltageEnabled | kRemote;
    case Cia402State::fault_reaction_active:
      return kReadyToSwitchOn | kSwitchedOn | kOperationEnabled | kFault | kVoltageEnabled | kRemote;
    case Cia402State::fault: return kFault | kRemote;
    case Cia402State::unknown: return 0x004F;  // matches nothing defined
  }
  return 0x004F;
}

}  // namespace walkreach::canopen
