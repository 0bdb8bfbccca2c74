// The simulated wall (plant/wall_obstacle.hpp): the tool point's Jacobian against finite differences of the
// direct kinematics, the spring and damper only pushing, the joint torque as the gradient of the wall's energy, and
// an arm that falls onto a floor and comes to rest on it with gravity balanced by the wall.
#include <Eigen/LU>
#include <gtest/gtest.h>

#include <cmath>

#include "arm_math/kinematics.hpp"
#include "simulated_arm_test_support.hpp"
#include "wall_obstacle.hpp"

namespace arm {
namespace {

ArmGeometry geometryWithTool() {
  ArmGeometry g;
  g.tcp_offset_m = 0.05;  // so that joint 3 carries the tool point too
  return g;
}

Eigen::Vector2d toolPoint(const ArmGeometry& g, const JointVector& q) {
  const Pose2d p = forwardKinematics(g, q);
  return {p.x, p.y};
}

TEST(WallObstacle, TheJacobianIsTheDerivativeOfTheToolPoint) {
  const ArmGeometry g = geometryWithTool();
  for (const JointVector& q : {JointVector{0.3, -0.5, 0.8}, JointVector{-1.2, 2.0, -0.4}, JointVector::Zero().eval()}) {
    const Eigen::Matrix<double, 2, kNumJoints> j = toolJacobian(g, q);
    for (int k = 0; k < kNumJoints; ++k) {
      const double h = 1e-6;
      JointVector up = q, down = q;
      up[k] += h;
      down[k] -= h;
      const Eigen::Vector2d numeric = (toolPoint(g, up) - toolPoint(g, down)) / (2 * h);
      EXPECT_NEAR(j(0, k), numeric.x(), 1e-9) << "joint " << k + 1;
      EXPECT_NEAR(j(1, k), numeric.y(), 1e-9) << "joint " << k + 1;
    }
  }
}

WallObstacleConfig wallAt(double x, double stiffness, double damping) {
  WallObstacleConfig c;
  c.enabled = true;
  c.point_m = {x, 0.0};
  c.normal = {-2.0, 0.0};  // not unit on purpose: the wall normalises it
  c.stiffness_N_m = stiffness;
  c.damping_N_s_m = damping;
  return c;
}

TEST(WallObstacle, ItPushesOnlyWhenTheToolIsInsideAndNeverPulls) {
  const ArmGeometry g;  // stretched along +x, the tool point (the wrist) is at x = 0.4
  const JointVector q = JointVector::Zero();
  EXPECT_EQ(WallObstacle(wallAt(0.45, 5000.0, 20.0), g).contact(q, JointVector::Zero()).force_N, 0.0);
  const WallObstacle wall(wallAt(0.39, 5000.0, 20.0), g);
  const WallContact still = wall.contact(q, JointVector::Zero());
  EXPECT_NEAR(still.depth_m, 0.01, 1e-12);
  EXPECT_NEAR(still.force_N, 50.0, 1e-9);
  // At q = 0 the tool point moves along +y for every joint: a push along -x gives no joint torque.
  EXPECT_NEAR(still.torque_Nm.norm(), 0.0, 1e-12);
  // Bent, going deeper at 0.1 m/s: spring and damper add; coming out fast, the damper cannot pull.
  const JointVector bent{0.2, -0.3, 0.1};
  const WallObstacle deep(wallAt(toolPoint(g, bent).x() - 0.01, 5000.0, 20.0), g);
  const Eigen::Matrix<double, 2, kNumJoints> j = toolJacobian(g, bent);
  const JointVector into = j.transpose() * (j * j.transpose()).inverse() * Eigen::Vector2d{0.1, 0.0};
  EXPECT_NEAR(deep.contact(bent, into).force_N, 5000.0 * 0.01 + 20.0 * 0.1, 1e-9);
  EXPECT_EQ(deep.contact(bent, -100.0 * into).force_N, 0.0);
}

TEST(WallObstacle, TheJointTorqueIsMinusTheGradientOfTheWallsEnergy) {
  const ArmGeometry g = geometryWithTool();
  const JointVector q{0.25, -0.4, 0.6};
  const double stiffness = 5000.0;
  const WallObstacle wall(wallAt(toolPoint(g, q).x() - 0.004, stiffness, 0.0), g);
  const auto energy = [&](const JointVector& at) {
    const double depth = wall.contact(at, JointVector::Zero()).depth_m;
    return 0.5 * stiffness * depth * depth;
  };
  const JointVector tau = wall.contact(q, JointVector::Zero()).torque_Nm;
  for (int k = 0; k < kNumJoints; ++k) {
    const double h = 1e-7;
    JointVector up = q, down = q;
    up[k] += h;
    down[k] -= h;
    EXPECT_NEAR(tau[k], -(energy(up) - energy(down)) / (2 * h), 1e-5) << "joint " << k + 1;
  }
}

TEST(WallObstacle, AnArmThatFallsOntoAFloorComesToRestOnItWithGravityBalanced) {
  SimulatedArmConfig config = simulatedArmConfig(configWith({"dynamics.model = \"rigid_body\""}));
  config.obstacle.enabled = true;
  config.obstacle.point_m = {0.0, -0.1};
  config.obstacle.normal = {0.0, 1.0};
  config.obstacle.stiffness_N_m = 5000.0;
  config.obstacle.damping_N_s_m = 50.0;
  SimulatedArm arm(config);
  // Joint 1 limp, joints 2 and 3 held straight by the drives' impedance: the stretched arm falls onto the floor,
  // bounces and settles on it.
  ActuatorCommand hold;
  hold.stiffness_Nm_rad = {0.0, 40.0, 2.0};
  hold.damping_Nm_s_rad = {0.05, 1.0, 0.05};
  double deepest = 0.0;
  for (int k = 0; k < 6000; ++k) {
    arm.command(hold, arm.tick());
    arm.step();
    deepest = std::max(deepest, arm.contact().depth_m);
  }
  const JointState& s = arm.truth();
  EXPECT_LT(s.velocity_rad_s.cwiseAbs().maxCoeff(), 1e-4) << "at rest";
  ASSERT_GT(arm.contact().force_N, 0.0) << "lying on the floor";
  EXPECT_LT(deepest, 0.02) << "a stiff floor: it never sinks far in";
  // At rest the drives and the floor together hold what gravity pulls: g(q) = tau + J' F.
  RigidBodyDynamics dynamics(config.dynamics.rigid_body);
  const JointVector gravity = dynamics.gravity(s.position_rad);
  const JointVector held = arm.appliedTorque() + arm.contact().torque_Nm;
  EXPECT_NEAR((gravity - held).norm(), 0.0, 1e-3 * gravity.norm()) << gravity.transpose() << " / " << held.transpose();
  EXPECT_GT(arm.contact().torque_Nm[0], 0.5 * gravity[0]) << "joint 1 rests on the floor, not on its drive";
}

TEST(WallObstacle, WithoutOneTheArmHasNoContact) {
  SimulatedArm arm(simulatedArmConfig(configWith(kRigidBody)));
  for (int k = 0; k < 100; ++k) driveOneTick(arm, torqueAt(k));
  EXPECT_EQ(arm.contact().force_N, 0.0);
  EXPECT_EQ(arm.contact().torque_Nm, JointVector::Zero());
}

}  // namespace
}  // namespace arm
