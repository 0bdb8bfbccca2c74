#include "arm_safety/loop_delay_monitor.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace arm {

LoopDelayMonitor::LoopDelayMonitor(const LoopDelayConfig& config) : config_(config) {
  if (config.window_ticks < 1 || config.window_ticks > kMaxWindowTicks) {
    throw std::invalid_argument("loop_delay: expected a window of 1.." + std::to_string(kMaxWindowTicks) +
                                " ticks, received " + std::to_string(config.window_ticks));
  }
  if (config.late_or_lost_limit < 0 || config.late_or_lost_limit >= config.window_ticks) {
    throw std::invalid_argument("loop_delay: expected a limit of 0.." + std::to_string(config.window_ticks - 1) +
                                " states, received " + std::to_string(config.late_or_lost_limit));
  }
  if (config.worst_case_delay_ticks < 0) {
    throw std::invalid_argument("loop_delay: expected a worst-case delay >= 0 ticks, received " +
                                std::to_string(config.worst_case_delay_ticks));
  }
}

void LoopDelayMonitor::reset() noexcept {
  has_seq_ = false;
  continuous_ = false;
  window_.fill(0);
  head_ = filled_ = bad_ = 0;
  lost_total_ = 0;
}

void LoopDelayMonitor::push(bool late) noexcept {
  uint8_t& slot = window_[static_cast<size_t>(head_)];
  if (filled_ == config_.window_ticks) bad_ -= slot;
  else ++filled_;
  slot = late ? 1 : 0;
  bad_ += slot;
  head_ = (head_ + 1) % config_.window_ticks;
}

bool LoopDelayMonitor::update(int64_t state_seq, int delay_ticks) noexcept {
  if (has_seq_ && state_seq > last_seq_) {
    const int64_t lost = state_seq - last_seq_ - 1;
    lost_total_ += lost;
    // Each lost state takes its place in the window; more than a window of them fills it. They are late with the
    // state after them (one stall), not after one on time; unknown, each is late.
    const bool each_late = delay_ticks < 0 || delay_ticks > config_.worst_case_delay_ticks;
    for (int64_t i = 0; i < std::min<int64_t>(lost, config_.window_ticks); ++i) push(each_late);
  } else if (has_seq_ && state_seq == last_seq_) {
    // The same state again: a lockstep plant resending it because no answer came in time. That is a late loop,
    // not a restart.
    continuous_ = false;
    push(true);
    return bad_ > config_.late_or_lost_limit;
  } else if (has_seq_) {
    window_.fill(0);  // a seq that goes back: the plant or bridge started again
    head_ = filled_ = bad_ = 0;
  }
  continuous_ = has_seq_ && state_seq == last_seq_ + 1;
  has_seq_ = true;
  last_seq_ = state_seq;
  push(delay_ticks > config_.worst_case_delay_ticks);  // unknown (negative) is on time
  return bad_ > config_.late_or_lost_limit;
}

}  // namespace arm
