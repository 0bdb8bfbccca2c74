#pragma once
// The plant's own evidence that the loop cannot be trusted, free-running (in lockstep simulated time waits for the
// controller): on each tick, how many ticks old the state is that the command in force answers. When more than
// controller.reflexes.loop_delay_late_states of the last loop_delay_window_ticks ticks ran on a command older than
// controller.worst_case_delay_ticks, the brakes hold the arm, until a whole window of ticks has run on time again.
// Fixed-size: no allocation, no exception.
#include <cstdint>

#include "arm_safety/loop_delay_monitor.hpp"

namespace arm {

class PlantLoopWatch {
 public:
  explicit PlantLoopWatch(const LoopDelayConfig& config) : monitor_(config), config_(config) {}

  // One tick from state `state_seq` on the command in force, which answers state `answered_seq` (-1: none, the
  // window starts afresh). True while the brakes are to hold the arm.
  bool tick(int64_t state_seq, int64_t answered_seq) noexcept;

  bool braking() const noexcept { return braking_; }
  int lateAtTrip() const noexcept { return late_at_trip_; }  // late ticks in the window when it tripped
  const LoopDelayConfig& config() const noexcept { return config_; }
  int64_t trips() const noexcept { return trips_; }

 private:
  LoopDelayMonitor monitor_;
  LoopDelayConfig config_;
  bool braking_ = false;
  int on_time_run_ = 0;  // braking: ticks on time in a row
  int late_at_trip_ = 0;
  int64_t trips_ = 0;
};

}  // namespace arm
