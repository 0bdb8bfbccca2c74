// The last line before the motors: torque, angle and velocity limits.
#include "arm_math/torque_guard.hpp"

#include <gtest/gtest.h>

namespace arm {
namespace {

JointLimits limits() {
  JointLimits l;
  l.min_rad = JointVector::Constant(-1.0);
  l.max_rad = JointVector::Constant(1.0);
  l.velocity_max_rad_s = JointVector::Constant(4.0);
  return l;
}
const JointVector kTorqueLimit = JointVector::Constant(20.0);

TEST(TorqueGuard, InsideEveryLimitTheTorqueIsUntouched) {
  const JointVector t{3.0, -2.0, 0.5};
  const GuardedTorque g = guardTorque(t, kTorqueLimit, limits(), JointVector{0.5, -0.5, 0.0},
                                      JointVector{3.9, -3.9, 0.0}, LimitPolicy::Clamp);
  EXPECT_EQ(g.torque_Nm, t);
  EXPECT_FALSE(g.clamped || g.limited || g.refused);
}

TEST(TorqueGuard, ClampsToTheActuatorLimit) {
  const GuardedTorque g = guardTorque(JointVector{25.0, -30.0, 1.0}, kTorqueLimit, limits(), JointVector::Zero(),
                                      JointVector::Zero(), LimitPolicy::Clamp);
  EXPECT_EQ(g.torque_Nm, (JointVector{20.0, -20.0, 1.0}));
  EXPECT_TRUE(g.clamped);
  EXPECT_FALSE(g.limited);
}

TEST(TorqueGuard, CutsOnlyTheTorqueThatPushesFurtherPastAnAngleLimit) {
  // Joint 1 at its upper limit pushed up: cut. Joint 2 at its lower limit pushed back inside: kept.
  const GuardedTorque g = guardTorque(JointVector{2.0, 2.0, -1.0}, kTorqueLimit, limits(), JointVector{1.0, -1.2, 0.0},
                                      JointVector::Zero(), LimitPolicy::Clamp);
  EXPECT_EQ(g.torque_Nm, (JointVector{0.0, 2.0, -1.0}));
  EXPECT_TRUE(g.limited);
}

TEST(TorqueGuard, CutsATorqueThatWouldSpeedAJointPastItsVelocityLimit) {
  // Joint 1 at -4 rad/s pushed further down: cut; joint 3 at +4 rad/s braked: kept.
  const GuardedTorque g = guardTorque(JointVector{-1.0, 0.0, -3.0}, kTorqueLimit, limits(), JointVector::Zero(),
                                      JointVector{-4.0, 0.0, 4.5}, LimitPolicy::Clamp);
  EXPECT_EQ(g.torque_Nm, (JointVector{0.0, 0.0, -3.0}));
  EXPECT_TRUE(g.limited);
}

TEST(TorqueGuard, RefusePolicyZeroesTheWholeCommand) {
  const GuardedTorque g = guardTorque(JointVector{1.0, 21.0, 1.0}, kTorqueLimit, limits(), JointVector::Zero(),
                                      JointVector::Zero(), LimitPolicy::Refuse);
  EXPECT_EQ(g.torque_Nm, JointVector::Zero());
  EXPECT_TRUE(g.refused);
  EXPECT_TRUE(g.clamped);
}

// ---- Commands with drive-side impedance ------------------------------------------------------------------------

ActuatorCommand impedance(const JointVector& q_ref, double k, double d, const JointVector& ff = JointVector::Zero()) {
  ActuatorCommand c;
  c.torque_Nm = ff;
  c.position_ref_rad = q_ref;
  c.stiffness_Nm_rad = JointVector::Constant(k);
  c.damping_Nm_s_rad = JointVector::Constant(d);
  return c;
}

TEST(GuardCommand, AnImpedanceWithinEveryLimitGoesThroughUntouched) {
  const ActuatorCommand c = impedance(JointVector(0.1, -0.2, 0.3), 50.0, 2.0, JointVector(1.0, 0.0, -1.0));
  const GuardedCommand g = guardCommand(c, kTorqueLimit, limits(), JointVector::Zero(), JointVector::Zero(),
                                        LimitPolicy::Clamp);
  EXPECT_FALSE(g.clamped || g.limited || g.refused);
  EXPECT_EQ(g.command.stiffness_Nm_rad, c.stiffness_Nm_rad);
  EXPECT_EQ(g.command.position_ref_rad, c.position_ref_rad);
  EXPECT_EQ(g.command.torque_Nm, c.torque_Nm);
}

TEST(GuardCommand, AnEffortBeyondTheTorqueLimitGetsItsGainsScaledToTheLimit) {
  // Joint 1: 400 N m/rad x 0.1 rad + 5 N m fed forward = 45 N m against a 20 N m limit: the drive would give it all.
  const ActuatorCommand c = impedance(JointVector(0.1, 0.0, 0.0), 400.0, 2.0, JointVector(5.0, 0.0, 0.0));
  const GuardedCommand g = guardCommand(c, kTorqueLimit, limits(), JointVector::Zero(), JointVector::Zero(),
                                        LimitPolicy::Clamp);
  EXPECT_TRUE(g.clamped);
  EXPECT_DOUBLE_EQ(g.command.effortAt(JointVector::Zero(), JointVector::Zero())[0], 20.0);
  EXPECT_DOUBLE_EQ(g.command.stiffness_Nm_rad[0], 400.0 * 15.0 / 40.0) << "softer by the part the limit leaves";
  EXPECT_DOUBLE_EQ(g.command.damping_Nm_s_rad[0], 2.0 * 15.0 / 40.0);
  EXPECT_EQ(g.command.torque_Nm[0], 5.0);
  EXPECT_EQ(g.command.stiffness_Nm_rad[1], 400.0) << "the others keep theirs";
}

TEST(GuardCommand, TheEffortIsCheckedAfterTheFeedForwardIsClamped) {
  // 50 N m fed forward, -60 from the stiffness: -10 as asked, but -40 once the feed-forward is clamped to 20.
  const ActuatorCommand c = impedance(JointVector(-0.6, 0.0, 0.0), 100.0, 0.0, JointVector(50.0, 0.0, 0.0));
  const GuardedCommand g = guardCommand(c, kTorqueLimit, limits(), JointVector::Zero(), JointVector::Zero(),
                                        LimitPolicy::Clamp);
  EXPECT_EQ(g.command.torque_Nm[0], 20.0);
  EXPECT_DOUBLE_EQ(g.command.effortAt(JointVector::Zero(), JointVector::Zero())[0], -20.0);
}

TEST(GuardCommand, AReferenceBeyondAnAngleLimitIsPulledInsideIt) {
  const ActuatorCommand c = impedance(JointVector(3.0, 0.0, 0.0), 5.0, 0.5);
  const JointVector q(0.9, 0.0, 0.0);
  const GuardedCommand g = guardCommand(c, kTorqueLimit, limits(), q, JointVector::Zero(), LimitPolicy::Clamp);
  EXPECT_EQ(g.command.position_ref_rad[0], 1.0) << "the joint's upper limit";
  EXPECT_DOUBLE_EQ(g.command.effortAt(q, JointVector::Zero())[0], 0.5);
}

TEST(GuardCommand, AnEffortPushingPastAnAngleLimitIsCut) {
  const ActuatorCommand c = impedance(JointVector(0.5, 0.0, 0.0), 5.0, 0.0, JointVector(10.0, 0.0, 0.0));
  const JointVector q(1.05, 0.0, 0.0);  // past its upper limit, pushed further by the feed-forward
  const GuardedCommand g = guardCommand(c, kTorqueLimit, limits(), q, JointVector::Zero(), LimitPolicy::Clamp);
  EXPECT_TRUE(g.limited);
  EXPECT_EQ(g.command.torque_Nm[0], 0.0);
  EXPECT_FALSE(g.command.hasImpedance(0));
}

TEST(GuardCommand, InfinityMinusInfinityFromHugeFiniteGainsAppliesNothing) {
  ActuatorCommand c = impedance(JointVector(1e10, 0.0, 0.0), 1e300, 0.0);
  c.damping_Nm_s_rad[0] = 1e300;
  c.velocity_ref_rad_s[0] = -1e10;
  const GuardedCommand g = guardCommand(c, kTorqueLimit, limits(), JointVector::Zero(), JointVector::Zero(),
                                        LimitPolicy::Clamp);
  EXPECT_EQ(g.command.torque_Nm[0], 0.0);
  EXPECT_FALSE(g.command.hasImpedance(0));
}

TEST(GuardCommand, RefusePolicyZeroesAnImpedanceThatAsksTooMuch) {
  const ActuatorCommand c = impedance(JointVector(0.1, 0.1, 0.1), 400.0, 1.0);
  const GuardedCommand g = guardCommand(c, kTorqueLimit, limits(), JointVector::Zero(), JointVector::Zero(),
                                        LimitPolicy::Refuse);
  EXPECT_TRUE(g.refused);
  EXPECT_EQ(g.command.torque_Nm, JointVector::Zero());
  EXPECT_FALSE(g.command.hasImpedance());
}

}  // namespace
}  // namespace arm
