// The controller's status names the line it follows (path_space, path_start, path_goal), so that a view can
// draw it: the arm's start and the target, in the space the line is straight in.
#include <gtest/gtest.h>

#include "in_process_arm.hpp"

namespace arm::test {
namespace {

TEST(ControllerStatusPath, NoTargetNoPath) {
  InProcessArm arm(/*lockstep=*/true);
  arm.startController();
  ASSERT_TRUE(arm.tickUntil([&] { return arm.seen().has_status && arm.status().states_received > 0; }));
  EXPECT_EQ(arm.status().path_space, arm::controller_status_t::PATH_NONE);
}

TEST(ControllerStatusPath, AJointTargetsLineRunsFromWhereTheArmWasToTheTarget) {
  InProcessArm arm(/*lockstep=*/true);
  arm.startController();
  ASSERT_TRUE(arm.tickUntil([&] { return arm.seen().has_status && arm.status().states_received > 0; }));
  const JointVector start(arm.state().position[0], arm.state().position[1], arm.state().position[2]);
  const JointVector goal(0.4, -0.6, 0.3);
  const int64_t id = arm.sendJointTarget(goal);
  ASSERT_TRUE(arm.tickUntil([&] { return arm.status().target_utime == id; }));
  const auto& s = arm.status();
  EXPECT_EQ(s.path_space, arm::controller_status_t::PATH_JOINT);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(s.path_start[i], start[i], 1e-9) << i;
    EXPECT_DOUBLE_EQ(s.path_goal[i], goal[i]) << i;
  }
  ASSERT_TRUE(arm.tickUntil([&] { return arm.targetSettled(id); }));
  EXPECT_DOUBLE_EQ(arm.status().path_goal[1], -0.6);  // still named while holding it
}

}  // namespace
}  // namespace arm::test
