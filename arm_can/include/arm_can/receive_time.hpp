#pragma once
// The kernel stamps a received CAN frame on CLOCK_REALTIME (SO_TIMESTAMPNS); the nodes keep their time on
// CLOCK_MONOTONIC (loop_clock.hpp). A stamp is carried over by its age: how long before the wall clock's now it was
// taken, counted back from the monotonic now read at the same moment. A wall-clock step between the stamp and now
// shifts that age: one that makes it negative clamps it to zero, one that makes it longer than kMaxStampAge_ns
// gives kNoReceiveTime, and the caller then uses its own time of reception.
#include <cstdint>

#include "arm_can/can_bus.hpp"

namespace arm::can {

inline constexpr int64_t kMaxStampAge_ns = 1'000'000'000;

constexpr int64_t monotonicFromRealtimeStamp(int64_t stamp_realtime_ns, int64_t realtime_now_ns,
                                             int64_t monotonic_now_ns) {
  const int64_t age_ns = realtime_now_ns - stamp_realtime_ns;
  if (age_ns < 0) return monotonic_now_ns;
  if (age_ns > kMaxStampAge_ns) return kNoReceiveTime;
  return monotonic_now_ns - age_ns;
}

}  // namespace arm::can
