// The lecture's cascade per joint: w_ref = sat(kp (q_ref - q), +-w_max), then the velocity PI gives the torque.
// Closed loop against the seed model with the course's default gains at 1 kHz.
#include "arm_math/joint_control.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "arm_math/seed_model.hpp"

namespace arm {
namespace {

constexpr double kJointTol = 1e-12;

TEST(JointControl, DefaultsAreTheLectures) {
  const JointControlConfig c;
  EXPECT_EQ(c.position_kp, JointVector::Constant(50.0));
  EXPECT_EQ(c.velocity_max_rad_s, JointVector::Constant(2.0));
  EXPECT_EQ(c.velocity.kp, JointVector(400.0, 300.0, 10.0));
}

TEST(JointControl, VelocityReferenceIsSaturatedProportional) {
  const JointControl control{JointControlConfig{}};
  // Large errors: 50 * (0.5, -0.3, 0.2) = (25, -15, 10), saturated at +-2.
  EXPECT_EQ(control.velocityReference({0.5, -0.3, 0.2}, JointVector::Zero()), JointVector(2.0, -2.0, 2.0));
  // Small errors: 50 * (0.01, -0.02, 0.03) = (0.5, -1, 1.5).
  const JointVector w = control.velocityReference({1.01, 0.98, -0.47}, {1.0, 1.0, -0.5});
  EXPECT_NEAR(w[0], 0.5, kJointTol);
  EXPECT_NEAR(w[1], -1.0, kJointTol);
  EXPECT_NEAR(w[2], 1.5, kJointTol);
  // No error, no motion.
  EXPECT_EQ(control.velocityReference({0.3, 0.3, 0.3}, {0.3, 0.3, 0.3}), JointVector::Zero());
}

TEST(JointControl, VelocityReferencePerJointGainsAndLimits) {
  JointControlConfig config;
  config.position_kp = {10.0, 20.0, 30.0};
  config.velocity_max_rad_s = {0.1, 1.0, 5.0};
  const JointControl control{config};
  // kp e = (10 * 0.5, 20 * -0.5, 30 * 0.1) = (5, -10, 3) -> (0.1, -1, 3).
  const JointVector w = control.velocityReference({0.5, -0.5, 0.1}, JointVector::Zero());
  EXPECT_NEAR(w[0], 0.1, kJointTol);
  EXPECT_NEAR(w[1], -1.0, kJointTol);
  EXPECT_NEAR(w[2], 3.0, kJointTol);
}

TEST(JointControl, UpdateGivesTheCascadeTorque) {
  JointControl control{JointControlConfig{}};
  const JointVector q_ref{0.001, -0.002, 0.003};
  const JointVector q = JointVector::Zero();
  const JointVector w{0.01, 0.0, -0.05};
  // w_ref = 50 * q_ref = (0.05, -0.1, 0.15); e = w_ref - w = (0.04, -0.1, 0.2);
  // T = kp e = (400 * 0.04, 300 * -0.1, 10 * 0.2) = (16, -30 -> -20, 2) with dt = 0.
  const JointVector t0 = control.update(q_ref, q, w, 0.0);
  EXPECT_NEAR(t0[0], 16.0, kJointTol);
  EXPECT_EQ(t0[1], -20.0);
  EXPECT_NEAR(t0[2], 2.0, kJointTol);
  // With dt = 1 ms the integral adds ki e dt = (100 * 0.04e-3, -, 4 * 0.2e-3) = (0.004, -, 0.0008);
  // joint 2 stays saturated and does not integrate (anti-windup).
  const JointVector t1 = control.update(q_ref, q, w, 0.001);
  EXPECT_NEAR(t1[0], 16.004, kJointTol);
  EXPECT_EQ(t1[1], -20.0);
  EXPECT_NEAR(t1[2], 2.0008, kJointTol);
  EXPECT_NEAR(control.velocityPi().integral()[0], 0.04e-3, 1e-18);
  EXPECT_EQ(control.velocityPi().integral()[1], 0.0);
  EXPECT_NEAR(control.velocityPi().integral()[2], 0.2e-3, 1e-18);
  control.reset();
  EXPECT_EQ(control.velocityPi().integral(), JointVector::Zero());
}

TEST(JointControl, InitializeIsBumpless) {
  JointControl control{JointControlConfig{}};
  const JointVector torque{2.5, -1.0, 0.1};
  const JointVector q_ref{0.2, 0.1, -0.1};
  const JointVector q{0.199, 0.1005, -0.1};
  const JointVector w{0.02, -0.01, 0.0};
  control.initialize(torque, q_ref, q, w);
  const JointVector e = control.velocityReference(q_ref, q) - w;  // (0.03, -0.015, 0)
  const JointVector t = control.update(q_ref, q, w, 0.001);
  const JointVector ki = control.velocityPi().config().ki;
  for (int i = 0; i < kNumJoints; ++i) {
    EXPECT_NEAR(t[i], torque[i], std::abs(ki[i] * e[i] * 0.001) + 1e-12) << "joint " << i;
  }
}

struct ClosedLoopResult {
  JointState state;
  JointVector last_torque = JointVector::Zero();
  double max_abs_torque = 0.0;
  double max_abs_velocity = 0.0;
  bool finite = true;
};

ClosedLoopResult runClosedLoop(const JointVector& q_ref, double seconds) {
  const SeedModelConfig model_config;  // dT = 1 ms and the lecture's masses
  const SeedModel model{model_config};
  JointControl control{JointControlConfig{}};  // kp 50, w_max 2, VelocityPiConfig defaults
  ClosedLoopResult r;
  const int ticks = static_cast<int>(std::lround(seconds / model_config.period_s));
  for (int k = 0; k < ticks; ++k) {
    r.last_torque = control.update(q_ref, r.state.position_rad, r.state.velocity_rad_s, model_config.period_s);
    model.step(r.state, r.last_torque);
    r.finite = r.finite && r.last_torque.allFinite() && r.state.position_rad.allFinite() &&
               r.state.velocity_rad_s.allFinite();
    r.max_abs_torque = std::max(r.max_abs_torque, r.last_torque.cwiseAbs().maxCoeff());
    r.max_abs_velocity = std::max(r.max_abs_velocity, r.state.velocity_rad_s.cwiseAbs().maxCoeff());
  }
  return r;
}

TEST(JointControlClosedLoop, HoldsAReferenceWithTheLecturesDefaultsAt1kHz) {
  const JointVector q_ref{0.5, -0.3, 0.2};
  const ClosedLoopResult r = runClosedLoop(q_ref, 5.0);
  ASSERT_TRUE(r.finite);
  const JointVector error = q_ref - r.state.position_rad;
  for (int i = 0; i < kNumJoints; ++i) {
    EXPECT_LT(std::abs(error[i]), 1e-4) << "joint " << i << " q " << r.state.position_rad.transpose();
    EXPECT_LT(std::abs(r.state.velocity_rad_s[i]), 1e-4) << "joint " << i;
  }
  EXPECT_LE(r.max_abs_torque, 20.0);
  // The position loop limits the speed to w_max = 2 rad/s (a small overshoot from the velocity loop allowed).
  EXPECT_LT(r.max_abs_velocity, 2.5);
  // Holding still, the torque balances the seed model's gravity: T = g M L cos(q).
  //   joint 1: 9.81 * 1.5 * 0.2 * cos(0.5), joint 2: 9.81 * 1.0 * 0.2 * cos(-0.3), joint 3: 9.81 * 0.5 * 0.02 * cos(0.2)
  const JointVector gravity{9.81 * 0.3 * std::cos(0.5), 9.81 * 0.2 * std::cos(-0.3), 9.81 * 0.01 * std::cos(0.2)};
  for (int i = 0; i < kNumJoints; ++i) {
    EXPECT_NEAR(r.last_torque[i], gravity[i], 1e-3 * gravity[i]) << "joint " << i;
  }
}

TEST(JointControlClosedLoop, ConvergesWithinASecond) {
  // kp = 50 gives a 20 ms position time constant; 2 rad/s covers 0.5 rad in 0.25 s.
  const JointVector q_ref{0.5, -0.3, 0.2};
  const ClosedLoopResult r = runClosedLoop(q_ref, 1.0);
  ASSERT_TRUE(r.finite);
  EXPECT_LT((q_ref - r.state.position_rad).cwiseAbs().maxCoeff(), 1e-2);
}

TEST(JointControlClosedLoop, LargeMoveAcrossGravity) {
  // From 0 to (-1.2, 1.5, -2.5): saturated speed most of the way; still settles in 5 s.
  const JointVector q_ref{-1.2, 1.5, -2.5};
  const ClosedLoopResult r = runClosedLoop(q_ref, 5.0);
  ASSERT_TRUE(r.finite);
  EXPECT_LT((q_ref - r.state.position_rad).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LT(r.state.velocity_rad_s.cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LE(r.max_abs_torque, 20.0);
}

}  // namespace
}  // namespace arm
