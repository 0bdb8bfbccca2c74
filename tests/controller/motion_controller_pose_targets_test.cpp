// MotionController's pose targets, closed over the seed model in-process: a straight line to the target, the
// configured elbow, and targets refused while the old one stays.
#include "motion_controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "arm_math/angles.hpp"
#include "arm_math/trapezoidal_profile.hpp"
#include "closed_loop_sim.hpp"
#include "motion_controller_test_support.hpp"

namespace arm {
namespace {

TEST(MotionController, ReachesAPoseAlongAStraightLineWithElbowUp) {
  const SystemConfig config = defaults();
  Sim sim(config);
  sim.run(0.05);
  const Pose2d start = sim.controller().toolPose();
  const TargetDecision d = sim.controller().setPoseTarget(kReachable, ElbowChoice::Default, 11);
  ASSERT_TRUE(d.accepted) << d.message;
  EXPECT_EQ(sim.controller().mode(), ControllerMode::Moving);
  EXPECT_EQ(sim.controller().targetKind(), TargetKind::Pose);
  EXPECT_EQ(sim.controller().targetId(), 11);
  EXPECT_EQ(sim.controller().targetElbow(), Elbow::Up);

  // The commanded path: FK(q_ref) on the straight (x, y, alpha) segment from the start to the target.
  const Eigen::Vector3d a = start.asVector();
  const Eigen::Vector3d b = sim.controller().targetPose().asVector();
  EXPECT_NEAR(b.z(), kReachable.alpha, 1e-12);
  const double length = (b - a).norm();
  const Eigen::Vector3d u = (b - a) / length;
  const double expected_duration = TrapezoidalProfile(length, config.controller.pose_trajectory).duration_s();

  double worst_off_line = 0.0;
  double worst_tracking_m = 0.0;
  double max_q2_ref = -kInf;
  double last_progress = 0.0;
  bool progress_monotonic = true;
  bool mode_sequence_ok = true;
  double first_holding_s = -1.0;
  const double t0 = sim.time();
  sim.observe([&] {
    MotionController& c = sim.controller();
    const Eigen::Vector3d p = forwardKinematics(c.geometry(), c.qRef()).asVector();
    const double along = (p - a).dot(u);
    worst_off_line = std::max(worst_off_line, ((p - a) - along * u).norm());
    worst_off_line = std::max({worst_off_line, -along, along - length});  // stays within the segment
    // The measured tool follows the commanded one closely (the cascade's tracking).
    const Pose2d tool = sim.pose();
    worst_tracking_m = std::max(worst_tracking_m, std::hypot(tool.x - p.x(), tool.y - p.y()));
    max_q2_ref = std::max(max_q2_ref, c.qRef()[1]);
    if (c.trajectoryProgress() < last_progress) progress_monotonic = false;
    last_progress = c.trajectoryProgress();
    if (c.mode() == ControllerMode::Holding && first_holding_s < 0.0) first_holding_s = sim.time() - t0;
    const ControllerMode want = first_holding_s < 0.0 ? ControllerMode::Moving : ControllerMode::Holding;
    if (c.mode() != want) mode_sequence_ok = false;
  });
  sim.run(expected_duration + 3.0);

  EXPECT_TRUE(mode_sequence_ok) << "mode must go Moving, then Holding, and nothing else";
  ASSERT_GT(first_holding_s, 0.0) << "never held";
  EXPECT_GE(first_holding_s, expected_duration - 1e-9) << "held before the trajectory ended";
  EXPECT_LT(first_holding_s, expected_duration + 2.0);
  EXPECT_DOUBLE_EQ(sim.controller().trajectoryProgress(), 1.0);
  EXPECT_TRUE(progress_monotonic);
  EXPECT_LT(worst_off_line, 1e-6) << "the commanded tool path left the straight line";
  EXPECT_LT(worst_tracking_m, 0.01) << "the tool lagged the commanded path by " << worst_tracking_m << " m";
  EXPECT_LE(max_q2_ref, 1e-9) << "the commanded elbow went down";

  EXPECT_TRUE(poseNear(sim.pose(), kReachable, 1e-3, 2e-3));
  EXPECT_LT(sim.q()[1], 0.0) << "elbow up means q2 < 0";
  EXPECT_EQ(sim.controller().mode(), ControllerMode::Holding);
  // The IK of the target on the elbow-up branch is where the joints end.
  const IkResult ik = inverseKinematics(sim.controller().geometry(), kReachable);
  ASSERT_TRUE(ik.ok());
  EXPECT_LT((sim.q() - ik.solution(Elbow::Up).q).cwiseAbs().maxCoeff(), 2e-3);
}

TEST(MotionController, ConfiguredDefaultElbowDownIsUsed) {
  const SystemConfig config = parseConfig("", "defaults", {"controller.elbow = \"down\""});
  Sim sim(config);
  sim.run(0.01);
  const TargetDecision d = sim.controller().setPoseTarget(kReachable, ElbowChoice::Default, 1);
  ASSERT_TRUE(d.accepted) << d.message;
  EXPECT_EQ(sim.controller().targetElbow(), Elbow::Down);
  ASSERT_GT(sim.runUntilHolding(10.0), 0.0);
  sim.run(1.0);
  EXPECT_TRUE(poseNear(sim.pose(), kReachable, 1e-3, 2e-3));
  EXPECT_GT(sim.q()[1], 0.0) << "elbow down means q2 > 0";
}

TEST(MotionController, UnreachableTargetIsRejectedAndTheOldOneStays) {
  Sim sim(defaults());
  moveToReachable(sim, 1);
  const Pose2d old_target = sim.controller().targetPose();
  const JointVector old_q_target = sim.controller().targetJoints();

  const TargetDecision d = sim.controller().setPoseTarget({0.5, 0.0, 0.0}, ElbowChoice::Default, 2);
  EXPECT_FALSE(d.accepted);
  EXPECT_TRUE(contains(d.message, "reach")) << d.message;
  EXPECT_EQ(sim.controller().targetId(), 1);
  EXPECT_EQ(sim.controller().targetKind(), TargetKind::Pose);
  EXPECT_EQ(sim.controller().targetPose().x, old_target.x);
  EXPECT_EQ(sim.controller().targetPose().y, old_target.y);
  EXPECT_EQ(sim.controller().targetJoints(), old_q_target);
  EXPECT_EQ(sim.controller().mode(), ControllerMode::Holding);

  sim.run(2.0);
  EXPECT_TRUE(poseNear(sim.pose(), kReachable, 1e-3, 2e-3)) << "the arm left the old target";
  EXPECT_EQ(sim.controller().mode(), ControllerMode::Holding);
}

TEST(MotionController, TargetInsideTheMinimumReachIsRejected) {
  // With L1 != L2 there is a hole around the base.
  Sim sim(parseConfig("", "defaults", {"arm.link_lengths_m = [0.25, 0.15, 0.02]"}));
  sim.run(0.01);
  const TargetDecision d = sim.controller().setPoseTarget({0.05, 0.0, 0.0}, ElbowChoice::Default, 3);
  EXPECT_FALSE(d.accepted);
  EXPECT_TRUE(contains(d.message, "reach")) << d.message;
  EXPECT_EQ(sim.controller().targetKind(), TargetKind::None);
  EXPECT_EQ(sim.controller().mode(), ControllerMode::Idle);
}

TEST(MotionController, NonFinitePoseTargetIsRejected) {
  Sim sim(defaults());
  moveToReachable(sim, 1);
  for (const Pose2d& bad : {Pose2d{kNaN, 0.1, 0.0}, Pose2d{0.3, kInf, 0.0}, Pose2d{0.3, 0.1, -kInf}}) {
    const TargetDecision d = sim.controller().setPoseTarget(bad, ElbowChoice::Default, 5);
    EXPECT_FALSE(d.accepted);
    EXPECT_TRUE(contains(d.message, "finite")) << d.message;
    EXPECT_EQ(sim.controller().targetId(), 1);
  }
  sim.run(0.5);
  EXPECT_TRUE(poseNear(sim.pose(), kReachable, 1e-3, 2e-3));
  EXPECT_TRUE(sim.q().allFinite());
}

TEST(MotionController, AlphaIsTakenTheShortWayRound) {
  Sim sim(defaults());
  moveToReachable(sim, 1);
  // The same orientation plus a full turn: nothing to do for the wrist.
  const Pose2d turned{kReachable.x, kReachable.y, kReachable.alpha + kTwoPi};
  const TargetDecision d = sim.controller().setPoseTarget(turned, ElbowChoice::Default, 2);
  ASSERT_TRUE(d.accepted) << d.message;
  EXPECT_NEAR(sim.controller().targetPose().alpha, kReachable.alpha, 1e-9);
  const JointVector before = sim.q();
  ASSERT_GT(sim.runUntilHolding(5.0), 0.0);
  EXPECT_LT((sim.q() - before).cwiseAbs().maxCoeff(), 2e-3);
}

}  // namespace
}  // namespace arm
