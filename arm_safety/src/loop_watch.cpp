#include "arm_safety/loop_watch.hpp"

#include <algorithm>

namespace arm {

bool LoopWatch::tick(int64_t state_seq, int64_t answered_seq) noexcept {
  if (answered_seq < 0) {
    monitor_.reset();
    on_time_run_ = 0;
    return holding_;
  }
  // The command answering state n, in force on the tick from state n, is on time: delay 0.
  const auto delay = static_cast<int>(std::min<int64_t>(state_seq - answered_seq, 1'000'000));
  if (holding_) {
    on_time_run_ = delay <= config_.worst_case_delay_ticks ? on_time_run_ + 1 : 0;
    if (on_time_run_ >= config_.window_ticks) {
      holding_ = false;
      monitor_.reset();
    }
    return holding_;
  }
  if (monitor_.update(state_seq, delay)) {
    holding_ = true;
    on_time_run_ = 0;
    late_at_trip_ = monitor_.lateOrLost();
    ++trips_;
  }
  return holding_;
}

void LoopWatch::reset() noexcept {
  holding_ = false;
  on_time_run_ = 0;
  monitor_.reset();
}

}  // namespace arm
