#pragma once
// The plant's and the bridge's own evidence that the loop cannot be trusted (the plant free-running: in lockstep
// simulated time waits for the controller): on each tick, how many ticks old the state is that the command in force answers. When more than
// controller.reflexes.loop_delay_late_states of the last loop_delay_window_ticks ticks ran on a command older than
// the worst case (the delay the controller's loops are proven stable with: controller/fallback_check.hpp's
// peerLoopWatch), the arm is held (the plant's brakes, the drives' own position hold), until a
// whole window of ticks has run on time again.
// Fixed-size: no allocation, no exception.
#include <cstdint>

#include "arm_safety/loop_delay_monitor.hpp"

namespace arm {

class LoopWatch {
 public:
  explicit LoopWatch(const LoopDelayConfig& config) : monitor_(config), config_(config) {}

  // One tick from state `state_seq` on the command in force, which answers state `answered_seq` (-1: none, the
  // window starts afresh). True while the arm is to be held.
  bool tick(int64_t state_seq, int64_t answered_seq) noexcept;
  // Lets go and starts the window afresh (the arm is no longer held by this: disarmed, or armed again).
  void reset() noexcept;

  bool holding() const noexcept { return holding_; }
  int lateAtTrip() const noexcept { return late_at_trip_; }  // late ticks in the window when it tripped
  const LoopDelayConfig& config() const noexcept { return config_; }
  int64_t trips() const noexcept { return trips_; }

 private:
  LoopDelayMonitor monitor_;
  LoopDelayConfig config_;
  bool holding_ = false;
  int on_time_run_ = 0;  // holding: ticks on time in a row
  int late_at_trip_ = 0;
  int64_t trips_ = 0;
};

}  // namespace arm
