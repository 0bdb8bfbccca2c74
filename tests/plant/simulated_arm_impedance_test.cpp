// SimulatedArm's actuators close a command's drive-side impedance on the true state, at every integrator substep,
// as a drive does at its own rate: the torque they give, its limit, and an arm held by it through a long delay.
#include <gtest/gtest.h>

#include <cmath>

#include "simulated_arm.hpp"
#include "simulated_arm_test_support.hpp"

namespace arm {
namespace {

ActuatorCommand holdAt(const JointVector& q_ref, const JointVector& stiffness, const JointVector& damping) {
  ActuatorCommand c;
  c.position_ref_rad = q_ref;
  c.stiffness_Nm_rad = stiffness;
  c.damping_Nm_s_rad = damping;
  return c;
}

TEST(SimulatedArmImpedance, GivesTheLawsTorqueAtTheTrueStateWithinTheTorqueLimit) {
  SimulatedArm arm(simulatedArmConfig(configWith(plus(plus(kSeed, "plant.torque_limit_Nm = [20.0, 20.0, 0.5]"),
                                                      "plant.initial_position_rad = [0.0, 0.0, 0.0]"))));
  ActuatorCommand c = holdAt(JointVector(0.1, -0.2, 0.3), JointVector::Constant(10.0), JointVector::Constant(1.0));
  c.torque_Nm = JointVector(0.5, 0.0, 0.0);
  c.velocity_ref_rad_s = JointVector(0.2, 0.0, 0.0);
  arm.command(c, 0);
  // At rest at 0: 0.5 + 10 (0.1) + 1 (0.2) = 1.7; 10 (-0.2) = -2; joint 3's 3 N m cut to its 0.5 N m limit.
  const JointVector tau = arm.appliedTorque();
  EXPECT_DOUBLE_EQ(tau[0], 1.7);
  EXPECT_DOUBLE_EQ(tau[1], -2.0);
  EXPECT_DOUBLE_EQ(tau[2], 0.5);
  arm.step();
  EXPECT_EQ(arm.appliedTorque(), c.effortAt(arm.truth().position_rad, arm.truth().velocity_rad_s)
                                     .cwiseMax(JointVector(-20.0, -20.0, -0.5))
                                     .cwiseMin(JointVector(20.0, 20.0, 0.5)))
      << "after a step, the law at the new state";
}

TEST(SimulatedArmImpedance, APureTorqueCommandIsAppliedBitForBit) {
  SimulatedArm a(simulatedArmConfig(configWith(kRigidBody)));
  SimulatedArm b(simulatedArmConfig(configWith(kRigidBody)));
  for (int k = 0; k < 200; ++k) {
    a.command(torqueAt(k), a.tick());
    b.command(ActuatorCommand::pureTorque(torqueAt(k)), b.tick());
    a.step();
    b.step();
  }
  expectSameState(a.truth(), b.truth(), "after 200 ticks");
}

// A command sent once, acting 20 ticks after it was sent: the drive's own loop holds the rigid-body arm against
// gravity, within gravity / stiffness of the reference, because it acts on the state at each substep. Gains sized
// to each joint's inertia (joint 3 carries 0.0002 kg m^2: a damping of 1 there would be beyond a 4 kHz drive's).
TEST(SimulatedArmImpedance, HoldsTheRigidBodyArmThroughTwentyTicksOfDelay) {
  SimulatedArm arm(simulatedArmConfig(configWith(plus(kRigidBody, "plant.actuation_delay_us = 20000"))));
  const JointVector q_ref(0.4, -0.6, 0.2);
  const JointVector stiffness(60.0, 30.0, 1.0);
  arm.command(holdAt(q_ref, stiffness, JointVector(1.0, 0.5, 0.01)), 0);
  for (int k = 0; k < 4000; ++k) arm.step();
  const JointState& s = arm.truth();
  // The most gravity can ask of each joint (the arm stretched, 0.5 kg at each link's end): 5.0, 2.1, 0.1 N m.
  const JointVector gravity_Nm(5.0, 2.1, 0.1);
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_NEAR(s.position_rad[j], q_ref[j], gravity_Nm[j] / stiffness[j]) << "joint " << j + 1;
    EXPECT_NEAR(s.velocity_rad_s[j], 0.0, 1e-3) << "joint " << j + 1 << " at rest";
  }
}

}  // namespace
}  // namespace arm
