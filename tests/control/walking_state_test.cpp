// The walking controller's state machine (firmware/control/walking.hpp, docs/control.md
// "State machine"): the table against the documented one, transcribed here.
#include <gtest/gtest.h>

#include "firmware/control/walking.hpp"

namespace walkreach::control {
namespace {

constexpr WalkState kStates[] = {WalkState::standing, WalkState::walking,   WalkState::reaching,
                                 WalkState::holding,  WalkState::returning, WalkState::stopped};
constexpr WalkEvent kEvents[] = {WalkEvent::none,       WalkEvent::goal_accepted, WalkEvent::goal_changed,
                                 WalkEvent::walk_done,  WalkEvent::reach_done,    WalkEvent::hold_done,
                                 WalkEvent::returned,   WalkEvent::fault};

struct Documented {
  int number;
  WalkState from;
  WalkEvent event;
  WalkState to;
};
// docs/control.md, row by row; transition 7 from every state but stopped.
constexpr Documented kDocumented[] = {
    {1, WalkState::standing, WalkEvent::goal_accepted, WalkState::walking},
    {2, WalkState::walking, WalkEvent::goal_changed, WalkState::walking},
    {3, WalkState::walking, WalkEvent::walk_done, WalkState::reaching},
    {4, WalkState::reaching, WalkEvent::reach_done, WalkState::holding},
    {5, WalkState::holding, WalkEvent::hold_done, WalkState::returning},
    {6, WalkState::returning, WalkEvent::returned, WalkState::standing},
    {7, WalkState::standing, WalkEvent::fault, WalkState::stopped},
    {7, WalkState::walking, WalkEvent::fault, WalkState::stopped},
    {7, WalkState::reaching, WalkEvent::fault, WalkState::stopped},
    {7, WalkState::holding, WalkEvent::fault, WalkState::stopped},
    {7, WalkState::returning, WalkEvent::fault, WalkState::stopped},
};

TEST(WalkingStateMachine, table_is_the_documented_one_and_nothing_else) {
  int found = 0;
  for (WalkState s : kStates)
    for (WalkEvent e : kEvents) {
      const WalkTransition* t = find_transition(s, e);
      const Documented* doc = nullptr;
      for (const Documented& d : kDocumented)
        if (d.from == s && d.event == e) doc = &d;
      if (doc == nullptr) {
        EXPECT_EQ(t, nullptr) << name(s) << " + " << name(e) << " has an undocumented transition";
        continue;
      }
      ASSERT_NE(t, nullptr) << name(s) << " + " << name(e);
      EXPECT_EQ(t->number, doc->number);
      EXPECT_EQ(t->to, doc->to);
      ++found;
    }
  EXPECT_EQ(found, static_cast<int>(sizeof kDocumented / sizeof kDocumented[0]));
}

TEST(WalkingStateMachine, stopped_is_final_and_the_cycle_returns_to_standing) {
  for (WalkEvent e : kEvents) EXPECT_EQ(find_transition(WalkState::stopped, e), nullptr) << name(e);
  // the task cycle, event by event
  WalkState s = WalkState::standing;
  for (WalkEvent e : {WalkEvent::goal_accepted, WalkEvent::goal_changed, WalkEvent::walk_done, WalkEvent::reach_done,
                      WalkEvent::hold_done, WalkEvent::returned}) {
    const WalkTransition* t = find_transition(s, e);
    ASSERT_NE(t, nullptr) << name(s) << " + " << name(e);
    s = t->to;
  }
  EXPECT_EQ(s, WalkState::standing);
}

TEST(WalkingStateMachine, names_are_stable) {
  EXPECT_STREQ(name(WalkState::reaching), "reaching");
  EXPECT_STREQ(name(WalkEvent::walk_done), "walk_done");
  EXPECT_STREQ(name(GoalRefusal::behind), "behind");
  EXPECT_STREQ(name(static_cast<WalkState>(99)), "unknown");
}

}  // namespace
}  // namespace walkreach::control
