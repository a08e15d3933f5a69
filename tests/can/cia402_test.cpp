// The CiA 402 state machine against the standard's own tables, written out here as bit
// patterns (IEC 61800-7-201 Table 30 "State coding", Table 28 "Command coding", Fig. 18):
// every don't-care combination of the statusword decodes to the standard's state, and a
// master driving a device model reaches operation enabled through transitions 2, 3, 4.
#include "firmware/canopen/cia402.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

namespace walkreach::canopen {
namespace {

// Pattern "xxxx xxxx x0xx 0000": bit 15 first, x = don't care.
bool matches(const std::string& pattern, std::uint16_t value) {
  std::string bits;
  for (char c : pattern)
    if (c != ' ') bits += c;
  for (int i = 0; i < 16; ++i) {
    const char c = bits[static_cast<std::size_t>(i)];
    const bool bit = (value >> (15 - i)) & 1u;
    if (c == '0' && bit) return false;
    if (c == '1' && !bit) return false;
  }
  return true;
}

struct Coding {
  const char* pattern;
  Cia402State state;
};
const std::vector<Coding> kStandardStateCoding = {
    {"xxxx xxxx x0xx 0000", Cia402State::not_ready_to_switch_on},
    {"xxxx xxxx x1xx 0000", Cia402State::switch_on_disabled},
    {"xxxx xxxx x01x 0001", Cia402State::ready_to_switch_on},
    {"xxxx xxxx x01x 0011", Cia402State::switched_on},
    {"xxxx xxxx x01x 0111", Cia402State::operation_enabled},
    {"xxxx xxxx x00x 0111", Cia402State::quick_stop_active},
    {"xxxx xxxx x0xx 1111", Cia402State::fault_reaction_active},
    {"xxxx xxxx x0xx 1000", Cia402State::fault},
};

TEST(Cia402, every_statusword_decodes_to_the_standard_state_or_unknown) {
  for (std::uint32_t sw = 0; sw <= 0xFFFF; ++sw) {
    Cia402State expected = Cia402State::unknown;
    int hits = 0;
    for (const Coding& c : kStandardStateCoding)
      if (matches(c.pattern, static_cast<std::uint16_t>(sw))) expected = c.state, ++hits;
    ASSERT_LE(hits, 1) << "standard patterns overlap at " << sw;
    ASSERT_EQ(decode_statusword(static_cast<std::uint16_t>(sw)), expected) << "statusword 0x" << std::hex << sw;
  }
}

TEST(Cia402, encoded_statusword_decodes_to_its_state) {
  for (int s = 0; s <= 7; ++s) {
    const auto state = static_cast<Cia402State>(s);
    EXPECT_EQ(decode_statusword(encode_statusword(state)), state) << name(state);
  }
}

struct CommandCoding {
  const char* pattern;  // controlword bits 7, 3, 2, 1, 0 as "7 3210"
  std::uint16_t value;  // the command constant
};

TEST(Cia402, controlword_commands_have_the_standard_bits) {
  // Table 28: shutdown 0 x110, switch on 0 0111, switch on + enable 0 1111,
  // disable voltage 0 xx0x, quick stop 0 x01x, disable operation 0 0111, enable op 0 1111,
  // fault reset: rising edge of bit 7.
  EXPECT_TRUE(matches("xxxx xxxx 0xxx x110", controlword::kShutdown));
  EXPECT_TRUE(matches("xxxx xxxx 0xxx 0111", controlword::kSwitchOn));
  EXPECT_TRUE(matches("xxxx xxxx 0xxx 1111", controlword::kEnableOperation));
  EXPECT_TRUE(matches("xxxx xxxx 0xxx xx0x", controlword::kDisableVoltage));
  EXPECT_TRUE(matches("xxxx xxxx 0xxx x01x", controlword::kQuickStop));
  EXPECT_TRUE(matches("xxxx xxxx 1xxx xxxx", controlword::kFaultReset));
}

// Fig. 18 transitions, (from, controlword, to, number).
struct Transition {
  Cia402State from;
  std::uint16_t cw;
  Cia402State to;
  int number;
};
TEST(Cia402, device_takes_the_standard_transitions) {
  using S = Cia402State;
  const Transition table[] = {
      {S::not_ready_to_switch_on, 0x0000, S::switch_on_disabled, 1},
      {S::switch_on_disabled, 0x0006, S::ready_to_switch_on, 2},
      {S::ready_to_switch_on, 0x0007, S::switched_on, 3},
      {S::switched_on, 0x000F, S::operation_enabled, 4},
      {S::operation_enabled, 0x0007, S::switched_on, 5},
      {S::switched_on, 0x0006, S::ready_to_switch_on, 6},
      {S::ready_to_switch_on, 0x0000, S::switch_on_disabled, 7},
      {S::ready_to_switch_on, 0x0002, S::switch_on_disabled, 7},
      {S::operation_enabled, 0x0006, S::ready_to_switch_on, 8},
      {S::operation_enabled, 0x0000, S::switch_on_disabled, 9},
      {S::switched_on, 0x0000, S::switch_on_disabled, 10},
      {S::switched_on, 0x0002, S::switch_on_disabled, 10},
      {S::operation_enabled, 0x0002, S::quick_stop_active, 11},
      {S::quick_stop_active, 0x0000, S::switch_on_disabled, 12},
      {S::fault, 0x0080, S::switch_on_disabled, 15},
      {S::quick_stop_active, 0x000F, S::operation_enabled, 16},
  };
  for (const Transition& t : table) {
    std::uint8_t number = 0;
    EXPECT_EQ(device_step(t.from, t.cw, 0x0000, false, number), t.to) << name(t.from) << " cw " << t.cw;
    EXPECT_EQ(number, t.number) << name(t.from) << " cw " << t.cw;
  }
  std::uint8_t number = 0;
  EXPECT_EQ(device_step(S::operation_enabled, 0x000F, 0x000F, true, number), S::fault_reaction_active);
  EXPECT_EQ(number, 13);
  EXPECT_EQ(device_step(S::fault_reaction_active, 0x000F, 0x000F, false, number), S::fault);
  EXPECT_EQ(number, 14);
  // Fault reset needs an edge: bit 7 held high does nothing.
  EXPECT_EQ(device_step(S::fault, 0x0080, 0x0080, false, number), S::fault);
  EXPECT_EQ(number, 0);
}

// Runs master_step against device_step until the goal is reached; returns the transitions.
std::vector<int> drive_to(Cia402State& device, Cia402Goal goal, bool reset, int max_steps = 10) {
  std::vector<int> taken;
  std::uint16_t previous = 0;
  for (int i = 0; i < max_steps; ++i) {
    const Cia402Step step = master_step(decode_statusword(encode_statusword(device)), goal, reset, previous);
    std::uint8_t n = 0;
    device = device_step(device, step.controlword, previous, false, n);
    previous = step.controlword;
    if (n != 0) taken.push_back(n);
  }
  return taken;
}

TEST(Cia402, master_enables_through_2_3_4_and_stops_through_5) {
  Cia402State device = Cia402State::switch_on_disabled;
  EXPECT_EQ(drive_to(device, Cia402Goal::operation_enabled, false), (std::vector<int>{2, 3, 4}));
  EXPECT_EQ(device, Cia402State::operation_enabled);
  EXPECT_EQ(drive_to(device, Cia402Goal::switched_on, false), (std::vector<int>{5}));
  EXPECT_EQ(device, Cia402State::switched_on);
  EXPECT_EQ(drive_to(device, Cia402Goal::switch_on_disabled, false), (std::vector<int>{10}));
}

TEST(Cia402, fault_is_left_only_with_a_reset_then_reenabled) {
  Cia402State device = Cia402State::fault;
  EXPECT_TRUE(drive_to(device, Cia402Goal::operation_enabled, false).empty());
  EXPECT_EQ(device, Cia402State::fault);
  EXPECT_EQ(drive_to(device, Cia402Goal::operation_enabled, true), (std::vector<int>{15, 2, 3, 4}));
  EXPECT_EQ(device, Cia402State::operation_enabled);
}

TEST(Cia402, quick_stop_then_back_through_16) {
  Cia402State device = Cia402State::operation_enabled;
  EXPECT_EQ(drive_to(device, Cia402Goal::quick_stop, false), (std::vector<int>{11}));
  EXPECT_EQ(drive_to(device, Cia402Goal::operation_enabled, false), (std::vector<int>{16}));
}

}  // namespace
}  // namespace walkreach::canopen
