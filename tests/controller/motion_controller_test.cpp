// MotionController closed over the seed model in-process, stepped at 1 ms of simulated time.
#include "motion_controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "arm_math/angles.hpp"
#include "arm_math/seed_model.hpp"
#include "arm_math/trapezoidal_profile.hpp"
#include "closed_loop_sim.hpp"

namespace arm {
namespace {

constexpr double kG = 9.81;
const JointVector kLumpedMass_kg{1.5, 1.0, 0.5};  // M2 + M3 + Mend, M3 + Mend, Mend with 0.5 kg each
const JointVector kLength_m{0.2, 0.2, 0.02};
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

SystemConfig defaults() { return parseConfig("", "defaults"); }

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }


::testing::AssertionResult poseNear(const Pose2d& got, const Pose2d& want, double tol_m, double tol_rad) {
  const double dp = std::hypot(got.x - want.x, got.y - want.y);
  const double da = std::abs(wrapToPi(got.alpha - want.alpha));
  if (dp <= tol_m && da <= tol_rad) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "pose (" << got.x << ", " << got.y << ", " << got.alpha << ") vs target ("
                                       << want.x << ", " << want.y << ", " << want.alpha << "): position error "
                                       << dp << " m, angle error " << da << " rad";
}

const Pose2d kReachable{0.3, 0.1, degToRad(30.0)};

// Drives the arm from q = 0 to kReachable with the default elbow and waits until it holds.
void moveToReachable(Sim& sim, int64_t id = 1) {
  sim.run(0.01);
  const TargetDecision d = sim.controller().setPoseTarget(kReachable, ElbowChoice::Default, id);
  ASSERT_TRUE(d.accepted) << d.message;
  ASSERT_GT(sim.runUntilHolding(10.0), 0.0) << "never reached the target";
  sim.run(1.0);
}

// ---------------------------------------------------------------------------------------------
// Before the first state, and idle

TEST(MotionController, RejectsTargetsBeforeAnyState) {
  MotionController controller(motionControllerConfig(defaults()));
  EXPECT_FALSE(controller.hasState());
  const TargetDecision pose = controller.setPoseTarget(kReachable, ElbowChoice::Default, 7);
  EXPECT_FALSE(pose.accepted);
  EXPECT_TRUE(contains(pose.message, "ARM_STATE")) << pose.message;
  const TargetDecision joint = controller.setJointTarget({0.1, -0.2, 0.3}, 8);
  EXPECT_FALSE(joint.accepted);
  EXPECT_FALSE(joint.message.empty());
  EXPECT_EQ(controller.targetKind(), TargetKind::None);
  EXPECT_EQ(controller.targetId(), 0);
  EXPECT_EQ(controller.mode(), ControllerMode::Idle);

  // One state later the same target is fine.
  controller.update(JointVector::Zero(), JointVector::Zero(), JointVector::Zero(), true, 0.0);
  EXPECT_TRUE(controller.hasState());
  EXPECT_TRUE(controller.setPoseTarget(kReachable, ElbowChoice::Default, 7).accepted);
  EXPECT_EQ(controller.targetId(), 7);
}

TEST(MotionController, IdleHoldsTheArmUpFromTheStretchedStart) {
  Sim sim(defaults());
  double worst = 0.0;
  sim.observe([&] { worst = std::max(worst, sim.q().cwiseAbs().maxCoeff()); });
  sim.run(2.0);
  EXPECT_EQ(sim.controller().mode(), ControllerMode::Idle);
  EXPECT_EQ(sim.controller().targetKind(), TargetKind::None);
  EXPECT_EQ(sim.controller().qRef(), JointVector::Zero());
  EXPECT_LT(worst, 0.01) << "the arm sagged by " << worst << " rad";
  EXPECT_LT(sim.w().cwiseAbs().maxCoeff(), 1e-3);
}

TEST(MotionController, IdleHoldsTheFirstMeasuredPosition) {
  const JointVector q0{0.4, -0.9, 0.6};
  Sim sim(defaults(), q0);
  double worst = 0.0;
  sim.observe([&] { worst = std::max(worst, (sim.q() - q0).cwiseAbs().maxCoeff()); });
  sim.run(2.0);
  EXPECT_EQ(sim.controller().mode(), ControllerMode::Idle);
  EXPECT_EQ(sim.controller().qRef(), q0);
  EXPECT_LT(worst, 0.01) << "the arm moved by " << worst << " rad";
}

// ---------------------------------------------------------------------------------------------
// Pose targets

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

// ---------------------------------------------------------------------------------------------
// Joint targets

TEST(MotionController, JointTargetOutsideTheLimitsIsRejectedNamingTheJoint) {
  Sim sim(defaults());
  sim.run(0.01);
  const TargetDecision d1 = sim.controller().setJointTarget({4.0, 0.0, 0.0}, 3);
  EXPECT_FALSE(d1.accepted);
  EXPECT_TRUE(contains(d1.message, "joint 1")) << d1.message;
  const TargetDecision d3 = sim.controller().setJointTarget({0.0, 0.5, -3.5}, 4);
  EXPECT_FALSE(d3.accepted);
  EXPECT_TRUE(contains(d3.message, "joint 3")) << d3.message;
  EXPECT_EQ(sim.controller().targetKind(), TargetKind::None);
  EXPECT_EQ(sim.controller().targetId(), 0);
  EXPECT_EQ(sim.controller().mode(), ControllerMode::Idle);
}

TEST(MotionController, JointTargetLimitsComeFromTheConfig) {
  Sim sim(parseConfig("", "defaults", {"arm.joint_max_rad = [3.14, 1.0, 3.14]"}));
  sim.run(0.01);
  const TargetDecision d = sim.controller().setJointTarget({0.0, 1.2, 0.0}, 3);
  EXPECT_FALSE(d.accepted);
  EXPECT_TRUE(contains(d.message, "joint 2")) << d.message;
  EXPECT_TRUE(sim.controller().setJointTarget({0.0, 0.9, 0.0}, 4).accepted);
}

TEST(MotionController, NonFiniteJointTargetIsRejected) {
  Sim sim(defaults());
  sim.run(0.01);
  for (const JointVector& bad : {JointVector(kNaN, 0.0, 0.0), JointVector(0.0, kInf, 0.0), JointVector(0.0, 0.0, -kInf)}) {
    const TargetDecision d = sim.controller().setJointTarget(bad, 9);
    EXPECT_FALSE(d.accepted);
    EXPECT_TRUE(contains(d.message, "finite")) << d.message;
  }
  EXPECT_EQ(sim.controller().targetKind(), TargetKind::None);
}

TEST(MotionController, ReachesAJointTargetAlongAJointSpaceLine) {
  const SystemConfig config = defaults();
  Sim sim(config);
  sim.run(0.01);
  const JointVector start = sim.controller().q();
  const JointVector target{0.5, -0.8, 0.3};
  const TargetDecision d = sim.controller().setJointTarget(target, 21);
  ASSERT_TRUE(d.accepted) << d.message;
  EXPECT_EQ(sim.controller().mode(), ControllerMode::Moving);
  EXPECT_EQ(sim.controller().targetKind(), TargetKind::Joint);
  EXPECT_EQ(sim.controller().targetJoints(), target);
  EXPECT_TRUE(poseNear(sim.controller().targetPose(), forwardKinematics(config.geometry, target), 1e-12, 1e-12));

  const JointVector u = (target - start).normalized();
  double worst_off_line = 0.0;
  sim.observe([&] {
    const JointVector r = sim.controller().qRef() - start;
    worst_off_line = std::max(worst_off_line, (r - r.dot(u) * u).norm());
  });
  const double length = (target - start).norm();
  const double duration = TrapezoidalProfile(length, config.controller.joint_trajectory).duration_s();
  const double took = sim.runUntilHolding(duration + 3.0);
  ASSERT_GT(took, 0.0) << "never held";
  EXPECT_GE(took, duration - 1e-9);
  sim.run(1.0);
  EXPECT_LT(worst_off_line, 1e-9);
  EXPECT_LT((sim.q() - target).cwiseAbs().maxCoeff(), 2e-3) << "q = " << sim.q().transpose();
  EXPECT_EQ(sim.controller().mode(), ControllerMode::Holding);
}

// ---------------------------------------------------------------------------------------------
// Elbow choices

TEST(MotionController, ElbowDownFromElbowUpMovesInJointSpace) {
  Sim sim(defaults());
  moveToReachable(sim, 1);
  ASSERT_LT(sim.q()[1], -0.1);
  const TargetDecision d = sim.controller().setPoseTarget(kReachable, ElbowChoice::Down, 2);
  ASSERT_TRUE(d.accepted) << d.message;
  EXPECT_TRUE(contains(d.message, "joint space")) << d.message;
  EXPECT_EQ(sim.controller().targetElbow(), Elbow::Down);
  EXPECT_EQ(sim.controller().mode(), ControllerMode::Moving);
  ASSERT_GT(sim.runUntilHolding(15.0), 0.0) << "never held";
  sim.run(1.0);
  EXPECT_GT(sim.q()[1], 0.0) << "q = " << sim.q().transpose();
  EXPECT_TRUE(poseNear(sim.pose(), kReachable, 1e-3, 2e-3));
  const IkResult ik = inverseKinematics(sim.controller().geometry(), kReachable);
  EXPECT_LT((sim.q() - ik.solution(Elbow::Down).q).cwiseAbs().maxCoeff(), 2e-3);
}

// The IK branch whose joints are nearer the arm's (angles compared the short way round).
Elbow nearerBranch(const ArmGeometry& geometry, const Pose2d& pose, const JointVector& q) {
  const IkResult ik = inverseKinematics(geometry, pose, q[0]);
  auto distance = [&](Elbow e) {
    JointVector d;
    for (int i = 0; i < kNumJoints; ++i) d[i] = wrapToPi(ik.solution(e).q[i] - q[i]);
    return d.norm();
  };
  return distance(Elbow::Up) <= distance(Elbow::Down) ? Elbow::Up : Elbow::Down;
}

TEST(MotionController, ElbowNearestPicksTheSolutionNearestTheJoints) {
  const Pose2d goal{0.15, 0.25, degToRad(60.0)};
  struct Case {
    const char* name;
    JointVector q0;  // held in joint space first
  };
  std::vector<Elbow> chosen;
  for (const Case& c : {Case{"from elbow up", {0.9, -1.2, 0.5}}, Case{"from elbow down", {0.2, 1.3, -0.4}}}) {
    SCOPED_TRACE(c.name);
    Sim sim(defaults());
    sim.run(0.01);
    ASSERT_TRUE(sim.controller().setJointTarget(c.q0, 1).accepted);
    ASSERT_GT(sim.runUntilHolding(10.0), 0.0);
    const Elbow expected = nearerBranch(sim.controller().geometry(), goal, sim.q());
    const TargetDecision d = sim.controller().setPoseTarget(goal, ElbowChoice::Nearest, 2);
    ASSERT_TRUE(d.accepted) << d.message;
    EXPECT_EQ(sim.controller().targetElbow(), expected);
    ASSERT_GT(sim.runUntilHolding(15.0), 0.0);
    sim.run(1.0);
    EXPECT_TRUE(poseNear(sim.pose(), goal, 1e-3, 2e-3));
    EXPECT_EQ(elbowOf(sim.q()), expected) << "q = " << sim.q().transpose();
    chosen.push_back(expected);
  }
  // The two starts really were nearer different branches.
  ASSERT_EQ(chosen.size(), 2u);
  EXPECT_EQ(chosen[0], Elbow::Up);
  EXPECT_EQ(chosen[1], Elbow::Down);
}

// ---------------------------------------------------------------------------------------------
// Torques

TEST(MotionController, TorquesNeverExceedTorqueMax) {
  const SystemConfig config = defaults();
  Sim sim(config);
  moveToReachable(sim, 1);
  ASSERT_TRUE(sim.controller().setPoseTarget(kReachable, ElbowChoice::Down, 2).accepted);
  ASSERT_GT(sim.runUntilHolding(15.0), 0.0);
  ASSERT_TRUE(sim.controller().setJointTarget({-1.0, 1.5, -2.0}, 3).accepted);
  ASSERT_GT(sim.runUntilHolding(15.0), 0.0);
  const JointVector& limit = config.controller.joint_control.velocity.torque_max_Nm;
  for (int i = 0; i < kNumJoints; ++i) EXPECT_LE(sim.maxAbsTorque()[i], limit[i]) << "joint " << i + 1;
}

TEST(MotionController, TorquesSaturateAtALowTorqueMaxAndTheTargetIsStillReached) {
  // Low limits, still above gravity (2.94, 1.96, 0.098 N m at worst), so the clamp is really exercised.
  const SystemConfig config = parseConfig("", "defaults", {"controller.torque_limit_Nm = [3.5, 2.5, 0.15]"});
  Sim sim(config);
  sim.run(0.01);
  ASSERT_TRUE(sim.controller().setJointTarget({1.2, -1.5, 1.0}, 1).accepted);
  ASSERT_GT(sim.runUntilHolding(20.0), 0.0);
  sim.run(1.0);
  const JointVector& limit = config.controller.joint_control.velocity.torque_max_Nm;
  for (int i = 0; i < kNumJoints; ++i) {
    EXPECT_LE(sim.maxAbsTorque()[i], limit[i]) << "joint " << i + 1;
  }
  EXPECT_DOUBLE_EQ(sim.maxAbsTorque()[0], limit[0]) << "joint 1 never saturated: the test did not test the clamp";
  EXPECT_LT((sim.q() - JointVector(1.2, -1.5, 1.0)).cwiseAbs().maxCoeff(), 2e-3);
}

TEST(MotionController, HoldingTorqueIsGravityCompensation) {
  Sim sim(defaults());
  moveToReachable(sim, 1);
  sim.run(3.0);
  ASSERT_EQ(sim.controller().mode(), ControllerMode::Holding);
  const JointVector torque = sim.controller().torque();
  const JointVector q = sim.controller().q();
  for (int i = 0; i < kNumJoints; ++i) {
    const double gravity = kG * kLumpedMass_kg[i] * kLength_m[i] * std::cos(q[i]);
    ASSERT_GT(std::abs(gravity), 0.01 * kG * kLumpedMass_kg[i] * kLength_m[i]) << "pick a pose with cos q far from 0";
    EXPECT_NEAR(torque[i], gravity, 0.01 * std::abs(gravity)) << "joint " << i + 1 << " at q = " << q[i];
  }
}

TEST(MotionController, IdleTorqueAtTheStretchedStartIsGravityCompensation) {
  Sim sim(defaults());
  sim.run(4.0);
  const JointVector torque = sim.controller().torque();
  for (int i = 0; i < kNumJoints; ++i) {
    const double gravity = kG * kLumpedMass_kg[i] * kLength_m[i];  // cos 0 = 1: 2.943, 1.962, 0.0981 N m
    EXPECT_NEAR(torque[i], gravity, 0.01 * gravity) << "joint " << i + 1;
  }
}

TEST(MotionController, ModeNamesAreTheContractsWords) {
  EXPECT_STREQ(toString(ControllerMode::Idle), "idle");
  EXPECT_STREQ(toString(ControllerMode::Moving), "moving");
  EXPECT_STREQ(toString(ControllerMode::Holding), "holding");
  EXPECT_STREQ(toString(ControllerMode::Rejected), "rejected");
  EXPECT_STREQ(toString(ControllerMode::Fault), "fault");
}

}  // namespace
}  // namespace arm
