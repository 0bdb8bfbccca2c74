// The kernel's CLOCK_REALTIME receive stamp carried over to CLOCK_MONOTONIC by its age.
#include "arm_can/receive_time.hpp"

#include <gtest/gtest.h>

namespace arm::can {
namespace {

constexpr int64_t kRealtimeNow = 1'766'600'000'000'000'000;  // 2025-12-24, in ns since the epoch
constexpr int64_t kMonotonicNow = 5'000'000'000;              // 5 s after boot

TEST(ReceiveTime, AStampIsCarriedOverByItsAge) {
  EXPECT_EQ(monotonicFromRealtimeStamp(kRealtimeNow - 1'234'567, kRealtimeNow, kMonotonicNow), kMonotonicNow - 1'234'567);
  EXPECT_EQ(monotonicFromRealtimeStamp(kRealtimeNow, kRealtimeNow, kMonotonicNow), kMonotonicNow);
}

TEST(ReceiveTime, AStampAheadOfTheWallClockIsNow) {  // the wall clock stepped back since the frame arrived
  EXPECT_EQ(monotonicFromRealtimeStamp(kRealtimeNow + 10'000'000'000, kRealtimeNow, kMonotonicNow), kMonotonicNow);
}

TEST(ReceiveTime, AStampOlderThanASecondIsUnknown) {  // the wall clock stepped forward: the caller's time is better
  EXPECT_EQ(monotonicFromRealtimeStamp(kRealtimeNow - kMaxStampAge_ns, kRealtimeNow, kMonotonicNow),
            kMonotonicNow - kMaxStampAge_ns);
  EXPECT_EQ(monotonicFromRealtimeStamp(kRealtimeNow - kMaxStampAge_ns - 1, kRealtimeNow, kMonotonicNow),
            kNoReceiveTime);
}

}  // namespace
}  // namespace arm::can
