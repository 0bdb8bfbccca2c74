// Deadline: the one staleness rule of the command gate, the bridge and the controller.
#include "arm_loop/deadline.hpp"

#include <gtest/gtest.h>

namespace arm {
namespace {

constexpr int64_t kTimeout = 50'000'000;

TEST(Deadline, NeverExpiresBeforeItIsArmed) {
  const Deadline deadline(kTimeout);
  EXPECT_FALSE(deadline.armed());
  EXPECT_EQ(deadline.armedAtNs(), -1);
  EXPECT_FALSE(deadline.expired(0));
  EXPECT_FALSE(deadline.expired(1'000'000'000'000));
  EXPECT_EQ(deadline.timeoutNs(), kTimeout);
}

TEST(Deadline, ExpiresOnlyOnceMoreThanTheTimeoutHasPassed) {
  Deadline deadline(kTimeout);
  deadline.arm(1'000);
  EXPECT_TRUE(deadline.armed());
  EXPECT_EQ(deadline.armedAtNs(), 1'000);
  EXPECT_FALSE(deadline.expired(1'000));
  EXPECT_FALSE(deadline.expired(1'000 + kTimeout)) << "exactly the timeout is not yet stale";
  EXPECT_TRUE(deadline.expired(1'000 + kTimeout + 1));
}

TEST(Deadline, RemainingCountsDownThroughZeroToNegative) {
  Deadline deadline(kTimeout);
  deadline.arm(0);
  EXPECT_EQ(deadline.remaining(0), kTimeout);
  EXPECT_EQ(deadline.remaining(20'000'000), 30'000'000);
  EXPECT_EQ(deadline.remaining(kTimeout), 0);
  EXPECT_EQ(deadline.remaining(kTimeout + 5), -5);
}

TEST(Deadline, ArmingAgainRestartsItAndDisarmingStopsIt) {
  Deadline deadline(kTimeout);
  deadline.arm(0);
  deadline.arm(40'000'000);
  EXPECT_FALSE(deadline.expired(80'000'000)) << "the second sign of life counts from itself";
  EXPECT_TRUE(deadline.expired(90'000'001));
  deadline.disarm();
  EXPECT_FALSE(deadline.armed());
  EXPECT_FALSE(deadline.expired(1'000'000'000));
}

TEST(Deadline, AZeroTimeoutExpiresAtTheNextInstant) {
  Deadline deadline(0);
  deadline.arm(7);
  EXPECT_FALSE(deadline.expired(7));
  EXPECT_TRUE(deadline.expired(8));
}

}  // namespace
}  // namespace arm
