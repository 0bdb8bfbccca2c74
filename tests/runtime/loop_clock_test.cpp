// A node's utime follows its monotonic clock: a step of the wall clock never reaches the stamps.
#include "arm_loop/loop_clock.hpp"

#include <gtest/gtest.h>

namespace arm {
namespace {

TEST(LoopClock, UtimeStartsAtTheWallClockAndRisesWithTheMonotonicClock) {
  ManualClock source(5'000'000'000, 1'700'000'000'000'000);
  const LoopClock clock(source);
  EXPECT_EQ(clock.utime(), 1'700'000'000'000'000);
  source.advance(1'500'000);
  EXPECT_EQ(clock.nowNs(), 5'001'500'000);
  EXPECT_EQ(clock.utime(), 1'700'000'000'001'500);
}

TEST(LoopClock, AWallClockStepEitherWayDoesNotMoveTheUtime) {
  ManualClock source;
  const LoopClock clock(source);
  const int64_t before = clock.utime();
  source.stepWall(-10'000'000);  // NTP steps back 10 s
  source.advance(1'000'000);
  EXPECT_EQ(clock.utime(), before + 1000);
  source.stepWall(+3'600'000'000);  // and an hour forwards
  source.advance(1'000'000);
  EXPECT_EQ(clock.utime(), before + 2000);
}

TEST(LoopClock, TheSystemClockIsMonotonicAndNearTheWallClock) {
  const LoopClock clock(systemClock());
  const int64_t a = clock.nowNs();
  const int64_t b = clock.nowNs();
  EXPECT_LE(a, b);
  EXPECT_NEAR(static_cast<double>(clock.utime()), static_cast<double>(systemClock().wallUtime()), 60e6);
}

}  // namespace
}  // namespace arm
