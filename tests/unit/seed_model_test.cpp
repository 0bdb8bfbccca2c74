// The lecture's per-joint "seed" model (DESIGN.md "Dynamics"), explicit Euler at dT:
//   w(k+1) = w(k) - g dT cos q(k) - (b L / M) dT w(k) + dT T(k) / (M L)
//   q(k+1) = q(k) + dT w(k)
// Defaults: dT = 1 ms, L = (0.2, 0.2, 0.02), M2 = M3 = Mend = 0.5, b = 0.8, g = 9.81.
// Lumped masses: M1 = M2 + M3 + Mend = 1.5, M2' = M3 + Mend = 1.0, M3' = Mend = 0.5.
#include "arm_math/seed_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "arm_math/angles.hpp"

namespace arm {
namespace {

constexpr double kSeedTol = 1e-15;

TEST(SeedModel, NameAndLumpedMasses) {
  const SeedModel model{SeedModelConfig{}};
  EXPECT_EQ(std::string(model.name()), "seed");
  EXPECT_EQ(model.lumpedMass_kg(), JointVector(1.5, 1.0, 0.5));

  SeedModelConfig config;
  config.link2_mass_kg = 1.0;
  config.link3_mass_kg = 2.0;
  config.end_mass_kg = 0.25;
  EXPECT_EQ(SeedModel(config).lumpedMass_kg(), JointVector(3.25, 2.25, 0.25));
}

TEST(SeedModel, ItIsADynamicsModel) {
  const SeedModel seed{SeedModelConfig{}};
  const DynamicsModel& model = seed;
  JointState state;
  model.step(state, JointVector::Zero());
  EXPECT_NEAR(state.velocity_rad_s[0], -0.00981, kSeedTol);
}

TEST(SeedModel, FirstStepsFromRestHandComputed) {
  const SeedModel model{SeedModelConfig{}};
  JointState state;  // q = 0, w = 0
  const JointVector no_torque = JointVector::Zero();

  // Step 1: w1 = 0 - 9.81 * 0.001 * cos(0) - (bL/M) * 0.001 * 0 + 0 = -0.00981 for every joint;
  //         q1 = 0 + 0.001 * 0 = 0 (the position uses the old velocity).
  model.step(state, no_torque);
  for (int i = 0; i < kNumJoints; ++i) {
    EXPECT_NEAR(state.velocity_rad_s[i], -0.00981, kSeedTol) << "joint " << i;
    EXPECT_EQ(state.position_rad[i], 0.0) << "joint " << i;
  }

  // Step 2: q2 = 0 + 0.001 * (-0.00981) = -9.81e-6 for every joint.
  //   w2 = w1 - g dT cos(q1) - (b L / M) dT w1, with q1 = 0 so cos(q1) = 1:
  //   joint 1: b L / M = 0.8 * 0.2 / 1.5 = 0.10666...; 0.10666... * 0.001 * 0.00981 = 1.0464e-6
  //            w2 = -0.00981 - 0.00981 + 1.0464e-6 = -0.0196189536
  //   joint 2: b L / M = 0.8 * 0.2 / 1.0 = 0.16;   0.16 * 0.001 * 0.00981 = 1.5696e-6
  //            w2 = -0.01962 + 1.5696e-6 = -0.0196184304
  //   joint 3: b L / M = 0.8 * 0.02 / 0.5 = 0.032; 0.032 * 0.001 * 0.00981 = 3.1392e-7
  //            w2 = -0.01962 + 3.1392e-7 = -0.01961968608
  model.step(state, no_torque);
  EXPECT_NEAR(state.velocity_rad_s[0], -0.0196189536, kSeedTol);
  EXPECT_NEAR(state.velocity_rad_s[1], -0.0196184304, kSeedTol);
  EXPECT_NEAR(state.velocity_rad_s[2], -0.01961968608, kSeedTol);
  for (int i = 0; i < kNumJoints; ++i) EXPECT_NEAR(state.position_rad[i], -9.81e-6, 1e-20) << "joint " << i;

  // Step 3: q3 = q2 + dT w2, e.g. joint 1: -9.81e-6 + 0.001 * (-0.0196189536) = -2.94289536e-5.
  //   w3 = w2 - g dT cos(q2) - (b L / M) dT w2; cos(-9.81e-6) = 1 - 4.8e-11, so gravity adds
  //   -0.00981 * (1 - 4.81e-11) = -0.00981 + 4.7e-13, below the tolerance used here.
  //   joint 1: w3 = -0.0196189536 - 0.00981 + 0.10666... * 0.001 * 0.0196189536
  //               = -0.0294289536 + 2.09268838e-6 = -0.02942686091
  model.step(state, no_torque);
  EXPECT_NEAR(state.position_rad[0], -2.94289536e-5, 1e-19);
  EXPECT_NEAR(state.position_rad[1], -9.81e-6 - 0.0196184304e-3, 1e-19);
  EXPECT_NEAR(state.position_rad[2], -9.81e-6 - 0.01961968608e-3, 1e-19);
  EXPECT_NEAR(state.velocity_rad_s[0], -0.02942686091, 1e-11);
}

TEST(SeedModel, PositiveTorqueSpeedsTheJointUp) {
  // At q = pi/2 cos q = 0 (6e-17 in doubles), so only the torque acts:
  //   w1 = dT T / (M L): joint 1: 0.001 * 0.3 / (1.5 * 0.2) = 0.001
  //                      joint 2: 0.001 * 0.2 / (1.0 * 0.2) = 0.001
  //                      joint 3: 0.001 * 0.01 / (0.5 * 0.02) = 0.001
  const SeedModel model{SeedModelConfig{}};
  JointState state;
  state.position_rad = JointVector::Constant(kPi / 2);
  model.step(state, {0.3, 0.2, 0.01});
  for (int i = 0; i < kNumJoints; ++i) {
    EXPECT_NEAR(state.velocity_rad_s[i], 0.001, kSeedTol) << "joint " << i;
    EXPECT_EQ(state.position_rad[i], kPi / 2) << "joint " << i;
  }
  // The next step moves q up by dT w = 1e-6 and damps w by (b L / M) dT w; gravity still sees the old
  // q = pi/2 (explicit Euler), so it adds nothing:
  //   joint 1: w = 0.001 - 9.81 * 0.001 * cos(pi/2) - 0.10666... * 0.001 * 0.001 = 0.001 - 1.0666...e-7
  model.step(state, JointVector::Zero());
  EXPECT_NEAR(state.position_rad[0], kPi / 2 + 1e-6, kSeedTol);
  EXPECT_NEAR(state.velocity_rad_s[0], 0.001 - 0.8 * 0.2 / 1.5 * 1e-6, kSeedTol);
  // Step 3 feels gravity at q = pi/2 + 1e-6: cos = -sin(1e-6) = -1e-6, so + 9.81e-3 * 1e-6 = +9.81e-9.
  const double w2 = state.velocity_rad_s[0];
  model.step(state, JointVector::Zero());
  EXPECT_NEAR(state.velocity_rad_s[0], w2 + 9.81e-9 - 0.8 * 0.2 / 1.5 * 0.001 * w2, 1e-16);

  // A negative torque turns the other way.
  JointState other;
  other.position_rad = JointVector::Constant(kPi / 2);
  model.step(other, {-0.3, -0.2, -0.01});
  for (int i = 0; i < kNumJoints; ++i) EXPECT_NEAR(other.velocity_rad_s[i], -0.001, kSeedTol) << "joint " << i;
}

TEST(SeedModel, TorqueBalancingGravityHoldsTheArm) {
  // At q = 0 gravity pulls with g dT; T = g M L gives dT T / (M L) = g dT back.
  //   T = (9.81 * 1.5 * 0.2, 9.81 * 1.0 * 0.2, 9.81 * 0.5 * 0.02) = (2.943, 1.962, 0.0981)
  const SeedModel model{SeedModelConfig{}};
  JointState state;
  const JointVector torque{9.81 * 1.5 * 0.2, 9.81 * 1.0 * 0.2, 9.81 * 0.5 * 0.02};
  for (int k = 0; k < 1000; ++k) model.step(state, torque);
  for (int i = 0; i < kNumJoints; ++i) {
    EXPECT_NEAR(state.velocity_rad_s[i], 0.0, 1e-14) << "joint " << i;
    EXPECT_NEAR(state.position_rad[i], 0.0, 1e-14) << "joint " << i;
  }
  // Without the torque the arm falls: after 0.3 s roughly w = -g t = -2.9 rad/s, q = -g t^2 / 2 = -0.44 rad.
  JointState falling;
  for (int k = 0; k < 300; ++k) model.step(falling, JointVector::Zero());
  EXPECT_LT(falling.velocity_rad_s[0], -2.0);
  EXPECT_LT(falling.position_rad[0], -0.3);
}

TEST(SeedModel, GravityUsesEachJointsOwnRelativeAngle) {
  // The seed model's simplification: joint 2 at q2 = 0 feels full gravity even with q1 = pi/2,
  // and nothing couples the joints.
  const SeedModel model{SeedModelConfig{}};
  JointState state;
  state.position_rad = {kPi / 2, 0.0, kPi / 2};
  model.step(state, {0.3, 0.0, 0.0});
  EXPECT_NEAR(state.velocity_rad_s[0], 0.001, kSeedTol);     // torque only, cos(pi/2) = 0
  EXPECT_NEAR(state.velocity_rad_s[1], -0.00981, kSeedTol);  // gravity only, cos(0) = 1
  EXPECT_NEAR(state.velocity_rad_s[2], 0.0, kSeedTol);       // neither
}

TEST(SeedModel, DampingOpposesVelocity) {
  // At q = pi/2 with w = 1 and no torque: w' = 1 - (b L / M) dT = 1 - 0.8 * 0.2 / 1.5 * 0.001 = 0.99989333...
  const SeedModel model{SeedModelConfig{}};
  JointState state;
  state.position_rad = JointVector::Constant(kPi / 2);
  state.velocity_rad_s = {1.0, -1.0, 1.0};
  model.step(state, JointVector::Zero());
  EXPECT_NEAR(state.velocity_rad_s[0], 1.0 - 0.8 * 0.2 / 1.5 * 0.001, kSeedTol);
  EXPECT_NEAR(state.velocity_rad_s[1], -1.0 + 0.8 * 0.2 / 1.0 * 0.001, kSeedTol);
  EXPECT_NEAR(state.velocity_rad_s[2], 1.0 - 0.8 * 0.02 / 0.5 * 0.001, kSeedTol);
  EXPECT_NEAR(state.position_rad[0], kPi / 2 + 0.001, kSeedTol);
  EXPECT_NEAR(state.position_rad[1], kPi / 2 - 0.001, kSeedTol);
}

TEST(SeedModel, ConfigPeriodAndGravityAreUsed) {
  SeedModelConfig config;
  config.period_s = 0.01;
  config.gravity_m_s2 = 1.62;  // the Moon
  const SeedModel model{config};
  JointState state;
  model.step(state, JointVector::Zero());
  EXPECT_NEAR(state.velocity_rad_s[0], -0.0162, kSeedTol);
}

}  // namespace
}  // namespace arm
