#pragma once
// A fixed-rate tick on absolute CLOCK_MONOTONIC deadlines (timerfd with TFD_TIMER_ABSTIME): the kernel
// keeps start + k * period, so the loop never drifts, and late wake-ups show up as missed expirations.
// Given a histogram, it records each wake-up's lateness against its deadline (the loop's jitter).
#include <cstdint>

#include "arm_loop/latency_histogram.hpp"

namespace arm {

class PeriodicTimer {
 public:
  // Throws std::runtime_error if the timer cannot be made. wakeup_latency, if given, must outlive the timer.
  explicit PeriodicTimer(int64_t period_ns, LatencyHistogram* wakeup_latency = nullptr);
  ~PeriodicTimer();
  PeriodicTimer(const PeriodicTimer&) = delete;
  PeriodicTimer& operator=(const PeriodicTimer&) = delete;

  int fd() const { return fd_; }
  // Reads the expirations since the last call (0 if none). More than one means ticks were missed;
  // they are skipped, not replayed, and counted in overruns().
  uint64_t consumeExpirations();
  // The same, with the time of the wake-up from the caller (the loop's monotonicNs()).
  uint64_t consumeExpirations(int64_t now_ns);
  int64_t overruns() const { return overruns_; }
  int64_t period_ns() const { return period_ns_; }

 private:
  int fd_ = -1;
  int64_t period_ns_;
  int64_t overruns_ = 0;
  int64_t first_deadline_ns_ = 0;
  uint64_t expirations_ = 0;  // since start
  LatencyHistogram* wakeup_latency_;
};

}  // namespace arm
