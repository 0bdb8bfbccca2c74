// ARM_MOTION through the controller node, in-process in lockstep: each command is acknowledged in the status by its
// utime with what it did; stop and pause are never refused; a bad override, a replayed resume and bad bytes are
// refused or dropped with their reason and change nothing.
#include <arm/joint_target_t.hpp>
#include <arm/motion_command_t.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>
#include <string>

#include "in_process_arm.hpp"

namespace arm::test {
namespace {

using Motion = arm::motion_command_t;

bool startsWith(const std::string& text, const std::string& prefix) { return text.rfind(prefix, 0) == 0; }

class MotionCommands : public ::testing::Test {
 protected:
  MotionCommands() : arm_(/*lockstep=*/true) {
    arm_.startController();
    EXPECT_TRUE(arm_.tickUntil([&] { return arm_.seen().has_status && arm_.status().states_received > 0; }));
  }
  bool acknowledged(int64_t id) { return arm_.tickUntil([&] { return arm_.status().motion_utime == id; }, 200); }
  double q1() const { return arm_.state().position[0]; }

  InProcessArm arm_;
};

TEST_F(MotionCommands, StopMidMoveBrakesHoldsAndDropsTheTarget) {
  const int64_t target = arm_.sendJointTarget({2.0, 0.0, 0.0});
  ASSERT_TRUE(arm_.tickUntil([&] { return arm_.status().target_utime == target; }));
  arm_.ticks(1500);
  const double at_stop = q1();
  const int64_t stop = arm_.sendMotion(Motion::STOP);
  ASSERT_TRUE(acknowledged(stop));
  const auto& s = arm_.status();
  EXPECT_EQ(s.motion_action, Motion::STOP);
  EXPECT_EQ(s.motion_refused, 0);
  EXPECT_EQ(s.motion_reply, "stopping: braking along the path");
  EXPECT_EQ(s.motion_state, "stopping");
  ASSERT_TRUE(arm_.tickUntil([&] { return arm_.status().mode == "holding"; }, 5000));
  EXPECT_TRUE(startsWith(arm_.status().message, "stopped")) << arm_.status().message;
  EXPECT_EQ(arm_.status().target_type, arm::controller_status_t::TARGET_NONE);
  EXPECT_EQ(arm_.status().motion_state, "running");
  // At 0.75 rad/s (1.5 s at 0.5 rad/s^2) the braking distance is 0.5625 rad.
  arm_.ticks(2000);
  EXPECT_GT(q1() - at_stop, 0.5);
  EXPECT_LT(q1() - at_stop, 0.6);
  const double held = q1();
  arm_.ticks(1000);
  EXPECT_NEAR(q1(), held, 1e-4);
  EXPECT_LT(q1(), 1.9) << "the arm went on to the dropped target";
}

TEST_F(MotionCommands, StopOnAnIdleArmIsAcknowledgedAndChangesNothing) {
  arm_.ticks(1000);
  const double before = q1();
  const std::vector<double> ref_before = arm_.status().q_ref;
  const int64_t stop = arm_.sendMotion(Motion::STOP);
  ASSERT_TRUE(acknowledged(stop));
  EXPECT_EQ(arm_.status().motion_reply, "stop: nothing is moving (mode idle)");
  EXPECT_EQ(arm_.status().motion_refused, 0);
  EXPECT_EQ(arm_.status().mode, "idle");
  arm_.ticks(200);
  EXPECT_EQ(arm_.status().q_ref, ref_before) << "idle holds the same point";
  EXPECT_NEAR(q1(), before, 1e-4);
}

TEST_F(MotionCommands, PauseThenResumeReachesTheTarget) {
  const int64_t target = arm_.sendJointTarget({0.8, -0.4, 0.2});
  ASSERT_TRUE(arm_.tickUntil([&] { return arm_.status().target_utime == target; }));
  arm_.ticks(600);
  ASSERT_TRUE(acknowledged(arm_.sendMotion(Motion::PAUSE)));
  ASSERT_TRUE(arm_.tickUntil([&] { return arm_.status().motion_state == "paused"; }, 5000));
  EXPECT_EQ(arm_.status().mode, "moving");
  EXPECT_TRUE(startsWith(arm_.status().message, "paused at ")) << arm_.status().message;
  const double paused_at = q1();
  arm_.ticks(1000);
  EXPECT_NEAR(q1(), paused_at, 1e-3);
  ASSERT_TRUE(acknowledged(arm_.sendMotion(Motion::RESUME)));
  EXPECT_EQ(arm_.status().motion_reply, "resuming along the same path");
  ASSERT_TRUE(arm_.tickUntil([&] { return arm_.targetSettled(target); }, 20'000));
  EXPECT_NEAR(q1(), 0.8, 2e-3);
}

TEST_F(MotionCommands, TheOverrideIsReportedAndABadOneIsRefusedWithItsReason) {
  ASSERT_TRUE(acknowledged(arm_.sendMotion(Motion::SET_SPEED, 0.25)));
  EXPECT_EQ(arm_.status().motion_refused, 0);
  EXPECT_DOUBLE_EQ(arm_.status().speed_override, 0.25);
  ASSERT_TRUE(acknowledged(arm_.sendMotion(Motion::SET_SPEED, 1.5)));
  EXPECT_EQ(arm_.status().motion_refused, 1);
  EXPECT_EQ(arm_.status().motion_reply, "speed override 150 % is outside 1 to 100 %");
  EXPECT_DOUBLE_EQ(arm_.status().speed_override, 0.25);

  // NaN is dropped before it is taken: nothing acknowledges it, the counter says why.
  const int64_t non_finite = arm_.status().dropped_non_finite;
  const int64_t nan_id = arm_.sendMotion(Motion::SET_SPEED, std::numeric_limits<double>::quiet_NaN());
  arm_.ticks(100);
  EXPECT_NE(arm_.status().motion_utime, nan_id);
  EXPECT_EQ(arm_.status().dropped_non_finite, non_finite + 1);
  EXPECT_DOUBLE_EQ(arm_.status().speed_override, 0.25);

  // At 25 % the move's reference runs at a quarter of the speed: the target is still reached.
  const int64_t target = arm_.sendJointTarget({0.3, 0.0, 0.0});
  ASSERT_TRUE(arm_.tickUntil([&] { return arm_.status().target_utime == target; }));
  EXPECT_DOUBLE_EQ(arm_.status().speed_rate, 0.25);
  ASSERT_TRUE(arm_.tickUntil([&] { return arm_.targetSettled(target); }, 20'000));
}

TEST_F(MotionCommands, AnOldResumeIsARefusedReplayButAnOldStopStillStops) {
  const int64_t target = arm_.sendJointTarget({2.0, 0.0, 0.0});
  ASSERT_TRUE(arm_.tickUntil([&] { return arm_.status().target_utime == target; }));
  const int64_t pause = arm_.sendMotion(Motion::PAUSE, 0.0, 5'000'000);
  ASSERT_TRUE(acknowledged(pause));
  const int64_t old_resume = arm_.sendMotion(Motion::RESUME, 0.0, 4'000'000);
  ASSERT_TRUE(acknowledged(old_resume));
  EXPECT_EQ(arm_.status().motion_refused, 1);
  EXPECT_NE(arm_.status().motion_reply.find("older than the newest motion command's"), std::string::npos);
  ASSERT_TRUE(arm_.tickUntil([&] { return arm_.status().motion_state == "paused"; }, 5000));

  const int64_t old_stop = arm_.sendMotion(Motion::STOP, 0.0, 3'000'000);
  ASSERT_TRUE(acknowledged(old_stop));
  EXPECT_EQ(arm_.status().motion_refused, 0);
  EXPECT_EQ(arm_.status().mode, "holding");
  EXPECT_EQ(arm_.status().target_type, arm::controller_status_t::TARGET_NONE);
}

std::vector<uint8_t> jointTargetBytes(int64_t utime, double q1) {
  arm::joint_target_t t;
  t.utime = utime;
  t.num_joints = 3;
  t.position = {q1, 0.0, 0.0};
  std::vector<uint8_t> bytes(static_cast<size_t>(t.getEncodedSize()));
  t.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

TEST_F(MotionCommands, ACopyOfAStoppedTargetDoesNotStartItAgain) {
  const int64_t id = 900'000;
  arm_.publishAsIntruder(arm_.channels().joint_target, jointTargetBytes(id, 2.0));
  ASSERT_TRUE(arm_.tickUntil([&] { return arm_.status().target_utime == id; }));
  arm_.ticks(500);
  ASSERT_TRUE(acknowledged(arm_.sendMotion(Motion::STOP)));
  ASSERT_TRUE(arm_.tickUntil([&] { return arm_.status().mode == "holding"; }, 5000));
  // The sender had not seen its target acknowledged, and sends it again, as armctl does every 500 ms.
  arm_.publishAsIntruder(arm_.channels().joint_target, jointTargetBytes(id, 2.0));
  arm_.ticks(1000);
  EXPECT_EQ(arm_.status().target_type, arm::controller_status_t::TARGET_NONE);
  EXPECT_EQ(arm_.status().mode, "holding");
}

TEST_F(MotionCommands, ATargetTakenInWithALaterStopIsRefused) {
  // Both wait for the same wake-up: the target (the newest of its channel) is taken in after the stop, but it
  // reached the controller first, so the stop wins.
  const int64_t id = 910'000;
  arm_.publishAsIntruder(arm_.channels().joint_target, jointTargetBytes(id, 2.0));
  arm_.sendMotion(Motion::STOP);
  ASSERT_TRUE(arm_.tickUntil([&] { return arm_.status().last_rejected_utime == id; }));
  EXPECT_EQ(arm_.status().last_rejection, "a stop came after it: the target is not taken");
  arm_.ticks(500);
  EXPECT_EQ(arm_.status().target_type, arm::controller_status_t::TARGET_NONE);
}

TEST_F(MotionCommands, TwoCommandsInOneWakeUpAreEachAcknowledged) {
  const int64_t target = arm_.sendJointTarget({2.0, 0.0, 0.0});
  ASSERT_TRUE(arm_.tickUntil([&] { return arm_.status().target_utime == target; }));
  const int64_t pause = arm_.sendMotion(Motion::PAUSE);
  const int64_t speed = arm_.sendMotion(Motion::SET_SPEED, 0.5);
  ASSERT_TRUE(acknowledged(speed));
  const auto& acks = arm_.seen().motion_acks;
  EXPECT_NE(std::find(acks.begin(), acks.end(), pause), acks.end()) << "the pause was never named";
  ASSERT_TRUE(arm_.tickUntil([&] { return arm_.status().motion_state == "paused"; }, 5000));
}

TEST_F(MotionCommands, APauseTakenInWithAnEarlierTargetPausesThatTarget) {
  arm_.publishAsIntruder(arm_.channels().joint_target, jointTargetBytes(920'000, 2.0));
  arm_.sendMotion(Motion::PAUSE);
  ASSERT_TRUE(arm_.tickUntil([&] { return arm_.status().target_utime == 920'000; }));
  ASSERT_TRUE(arm_.tickUntil([&] { return arm_.status().motion_state == "paused"; }, 5000));
  const double held = q1();
  arm_.ticks(1000);
  EXPECT_NEAR(q1(), held, 1e-3);
}

TEST(MotionCommandsBeforeTheFirstState, AStopDropsTheWaitingTargetAndItsCopies) {
  InProcessArm arm(/*lockstep=*/true);
  arm.setPlantStopped(true);  // no state yet: a target waits for the first one
  arm.startController();
  arm.publishAsIntruder(arm.channels().joint_target, jointTargetBytes(930'000, 2.0));
  arm.ticks(10);
  arm.sendMotion(Motion::STOP);
  arm.ticks(10);
  arm.setPlantStopped(false);
  arm.publishAsIntruder(arm.channels().joint_target, jointTargetBytes(930'000, 2.0));  // its sender's repeat
  ASSERT_TRUE(arm.tickUntil([&] { return arm.seen().has_status && arm.status().states_received > 100; }));
  arm.ticks(1000);
  EXPECT_EQ(arm.status().target_type, arm::controller_status_t::TARGET_NONE);
  EXPECT_LT(std::abs(arm.state().position[0]), 0.05);
}

TEST_F(MotionCommands, BadBytesOnTheChannelAreDroppedByReason) {
  const DropCounters before = arm_.controller()->drops();
  arm_.publishAsIntruder(arm_.channels().motion, {1, 2, 3});
  arm::motion_command_t unknown;
  unknown.utime = 77;
  unknown.action = 9;
  unknown.speed = 0.0;
  std::vector<uint8_t> bytes(static_cast<size_t>(unknown.getEncodedSize()));
  unknown.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  arm_.publishAsIntruder(arm_.channels().motion, bytes);
  arm_.ticks(50);
  EXPECT_EQ(arm_.controller()->drops().undecodable, before.undecodable + 1);
  EXPECT_EQ(arm_.controller()->drops().out_of_range, before.out_of_range + 1);
  EXPECT_NE(arm_.status().motion_utime, 77);
  EXPECT_EQ(arm_.status().mode, "idle");
}

}  // namespace
}  // namespace arm::test
