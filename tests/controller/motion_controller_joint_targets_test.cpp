// MotionController's joint targets, closed over the seed model in-process: the configured limits, non-finite
// targets, and a line in joint space.
#include "motion_controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "arm_math/trapezoidal_profile.hpp"
#include "closed_loop_sim.hpp"
#include "motion_controller_test_support.hpp"

namespace arm {
namespace {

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

}  // namespace
}  // namespace arm
