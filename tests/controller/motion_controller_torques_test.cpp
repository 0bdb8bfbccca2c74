// MotionController's torques, closed over the seed model in-process: never beyond torque_max, saturating yet
// reaching the target, and gravity compensation while holding and idle.
#include "motion_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "closed_loop_sim.hpp"
#include "motion_controller_test_support.hpp"

namespace arm {
namespace {

constexpr double kG = 9.81;
const JointVector kLumpedMass_kg{1.5, 1.0, 0.5};  // M2 + M3 + Mend, M3 + Mend, Mend with 0.5 kg each
const JointVector kLength_m{0.2, 0.2, 0.02};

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

}  // namespace
}  // namespace arm
