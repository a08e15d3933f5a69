// Fixed-capacity FIFO of goals for backends that script goals (mock, simulation). No heap.
#pragma once

#include "hal/types.hpp"

namespace walkreach::hal {

class GoalQueue {
 public:
  static constexpr int kCapacity = 8;

  [[nodiscard]] bool push(const Goal& goal) {  // false when full: the goal is not queued
    if (count_ == kCapacity) return false;
    goals_[(head_ + count_) % kCapacity] = goal;
    ++count_;
    return true;
  }
  [[nodiscard]] bool pop(Goal& out) {  // false when empty
    if (count_ == 0) return false;
    out = goals_[head_];
    head_ = (head_ + 1) % kCapacity;
    --count_;
    return true;
  }

 private:
  Goal goals_[kCapacity] = {};
  int head_ = 0;
  int count_ = 0;
};

}  // namespace walkreach::hal
