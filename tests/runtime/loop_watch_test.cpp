// The plant's and bridge's own evidence (arm_safety/loop_watch.hpp): ticks that run on a command answering an old
// state, past the worst case, for more than the limit of a window, hold the arm; a whole window on time releases it.
#include "arm_safety/loop_watch.hpp"

#include <gtest/gtest.h>

namespace arm {
namespace {

LoopDelayConfig watchConfig() {
  LoopDelayConfig c;
  c.worst_case_delay_ticks = 2;
  c.window_ticks = 100;
  c.late_or_lost_limit = 50;
  return c;
}

TEST(LoopWatch, CommandsWithinTheWorstCaseNeverBrake) {
  LoopWatch watch(watchConfig());
  for (int64_t n = 0; n < 1000; ++n) ASSERT_FALSE(watch.tick(n, n - 2)) << n;
  EXPECT_EQ(watch.trips(), 0);
}

TEST(LoopWatch, CommandsTooOldForMoreThanHalfAWindowBrakeUntilAWindowIsOnTimeAgain) {
  LoopWatch watch(watchConfig());
  int64_t n = 0;
  for (; n < 100; ++n) watch.tick(n, n);
  // A starved controller: its answers are for states five ticks old.
  for (int late = 1; late <= 51; ++late, ++n) ASSERT_EQ(watch.tick(n, n - 5), late > 50) << "late ticks " << late;
  EXPECT_EQ(watch.lateAtTrip(), 51);
  EXPECT_EQ(watch.trips(), 1);
  for (int i = 0; i < 99; ++i, ++n) ASSERT_TRUE(watch.tick(n, n)) << "on time for " << i + 1 << " ticks";
  EXPECT_TRUE(watch.tick(n, n - 4)) << "a late one starts the count again";
  ++n;
  for (int i = 0; i < 99; ++i, ++n) ASSERT_TRUE(watch.tick(n, n));
  EXPECT_FALSE(watch.tick(n, n)) << "a whole window on time: the brakes are off";
  ++n;
  EXPECT_FALSE(watch.tick(n, n - 5)) << "and the window starts afresh";
}

TEST(LoopWatch, NoCommandInForceStartsTheWindowAfresh) {
  LoopWatch watch(watchConfig());
  int64_t n = 0;
  for (int i = 0; i < 50; ++i, ++n) watch.tick(n, n - 10);
  watch.tick(n, -1);  // the link timed out: zero torque, no command
  ++n;
  for (int i = 0; i < 50; ++i, ++n) ASSERT_FALSE(watch.tick(n, n - 10)) << "50 late after the reset: the limit";
  EXPECT_TRUE(watch.tick(n, n - 10));
}

}  // namespace
}  // namespace arm
