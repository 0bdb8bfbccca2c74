#pragma once
// The kernel's two clocks: CLOCK_MONOTONIC for deadlines and ages, CLOCK_REALTIME read once per node by
// LoopClock (loop_clock.hpp) to anchor its utime stamps, and by the operator tools for their target ids.
#include <time.h>

#include <cmath>
#include <cstdint>

namespace arm {

inline int64_t monotonicNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

// Microseconds since the epoch, the LCM utime convention.
inline int64_t wallUtime() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return int64_t{ts.tv_sec} * 1'000'000 + ts.tv_nsec / 1000;
}

// A duration from the config, in milliseconds, on the nanosecond scale of the clocks above.
inline int64_t msToNs(double ms) { return static_cast<int64_t>(std::llround(ms * 1e6)); }

}  // namespace arm
