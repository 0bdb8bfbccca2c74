// The display's pace: 1 kHz of states in, frames out at the requested rate, on absolute deadlines.
#include <gtest/gtest.h>

#include "frame_pacer.hpp"

namespace arm::view {
namespace {

constexpr int64_t kMs = 1'000'000;

TEST(FramePacer, DecimatesAKilohertzLoopToThirtyFramesASecond) {
  FramePacer pacer(30.0);
  int frames = 0;
  for (int64_t t = 1; t <= 10'000; ++t) frames += pacer.due(t * kMs) ? 1 : 0;  // 10 s of 1 ms ticks
  EXPECT_GE(frames, 299);
  EXPECT_LE(frames, 301);
}

TEST(FramePacer, KeepsAbsoluteDeadlinesWhenWakeUpsComeLate) {
  FramePacer pacer(50.0);  // 20 ms
  ASSERT_TRUE(pacer.due(1000 * kMs));
  EXPECT_FALSE(pacer.due(1019 * kMs));
  EXPECT_TRUE(pacer.due(1023 * kMs));  // 3 ms late ...
  EXPECT_EQ(pacer.untilNext(1023 * kMs), 17 * kMs);  // ... and the next is still at 1040 ms, not 1043 ms
  EXPECT_TRUE(pacer.due(1040 * kMs));
}

TEST(FramePacer, AfterAStallStartsAgainFromNowInsteadOfABurst) {
  FramePacer pacer(30.0);
  ASSERT_TRUE(pacer.due(1 * kMs));
  ASSERT_TRUE(pacer.due(2000 * kMs));  // two seconds without a wake-up
  EXPECT_FALSE(pacer.due(2001 * kMs));  // no catching up on 59 missed frames
  EXPECT_EQ(pacer.untilNext(2000 * kMs), pacer.period_ns());
}

}  // namespace
}  // namespace arm::view
