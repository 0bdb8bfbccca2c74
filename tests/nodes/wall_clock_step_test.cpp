// The wall clock stepped under running nodes (an NTP step, `date -s`): the stamps they publish keep rising with
// the monotonic clock, so the controller neither drops states as old nor integrates a jump as one dt.
#include <gtest/gtest.h>

#include "in_process_arm.hpp"

namespace arm::test {
namespace {

TEST(WallClockStep, StepsBackAndForthDoNotReachTheStampsNorTheMove) {
  InProcessArm arm(/*lockstep=*/false);
  arm.startController();
  const int64_t id = arm.sendJointTarget(JointVector(0.6, 0.9, -0.7));
  ASSERT_TRUE(arm.tickUntil([&] { return arm.status().mode == "moving"; }));
  arm.ticks(200);
  arm.clock().stepWall(-10'000'000);  // 10 s back
  arm.ticks(300);
  arm.clock().stepWall(+3'600'000'000);  // an hour forwards
  ASSERT_TRUE(arm.tickUntil([&] { return arm.targetSettled(id); }));
  EXPECT_EQ(arm.status().mode, "holding");
  EXPECT_EQ(arm.status().state_timeouts, 0);
  EXPECT_EQ(arm.status().dropped_not_increasing, 0) << "no state taken for old";

  const auto& states = arm.seen().states;
  ASSERT_GT(states.size(), 1000u);
  for (size_t k = 1; k < states.size(); ++k) {
    const auto& a = states[k - 1].state;
    const auto& b = states[k].state;
    ASSERT_EQ(b.seq, a.seq + 1);
    ASSERT_EQ(b.utime - a.utime, 1000) << "state " << b.seq << ": one period, whatever the wall clock did";
  }
  const auto& commands = arm.seen().commands;
  for (size_t k = 1; k < commands.size(); ++k) {
    ASSERT_EQ(commands[k].utime - commands[k - 1].utime, 1000) << "command " << commands[k].seq;
  }
}

}  // namespace
}  // namespace arm::test
