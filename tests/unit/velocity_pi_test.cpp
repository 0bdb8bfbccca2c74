// Velocity PI per joint: T = sat(kp e + ki integral(e), +-T_max), with conditional-integration anti-windup.
// Defaults (DESIGN.md): (kp, ki) = (400, 100), (300, 100), (10, 4); T_max = 20 N m.
#include "arm_math/velocity_pi.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace arm {
namespace {

constexpr double kPiTol = 1e-12;
constexpr double kDt = 0.001;

TEST(VelocityPi, DefaultsAreTheLectures) {
  const VelocityPiConfig c;
  EXPECT_EQ(c.kp, JointVector(400.0, 300.0, 10.0));
  EXPECT_EQ(c.ki, JointVector(100.0, 100.0, 4.0));
  EXPECT_EQ(c.torque_max_Nm, JointVector::Constant(20.0));
}

TEST(VelocityPi, PureProportionalWithEmptyIntegralAndZeroDt) {
  VelocityPi pi{VelocityPiConfig{}};
  // kp e = (400 * 0.01, 300 * 0.02, 10 * 0.5) = (4, 6, 5)
  const JointVector t = pi.update({0.01, 0.02, 0.5}, 0.0);
  EXPECT_NEAR(t[0], 4.0, kPiTol);
  EXPECT_NEAR(t[1], 6.0, kPiTol);
  EXPECT_NEAR(t[2], 5.0, kPiTol);
  EXPECT_EQ(pi.integral(), JointVector::Zero());
  // Negative errors, negative torques: (400 * -0.03, 300 * -0.01, 10 * -1) = (-12, -3, -10)
  const JointVector n = pi.update({-0.03, -0.01, -1.0}, 0.0);
  EXPECT_NEAR(n[0], -12.0, kPiTol);
  EXPECT_NEAR(n[1], -3.0, kPiTol);
  EXPECT_NEAR(n[2], -10.0, kPiTol);
}

TEST(VelocityPi, IntegratesErrorTimesDt) {
  VelocityPi pi{VelocityPiConfig{}};
  const JointVector e{0.01, -0.02, 0.5};
  JointVector t;
  for (int k = 0; k < 3; ++k) t = pi.update(e, kDt);
  // integral = 3 * e * dT = (3e-5, -6e-5, 1.5e-3)
  EXPECT_NEAR(pi.integral()[0], 3e-5, 1e-18);
  EXPECT_NEAR(pi.integral()[1], -6e-5, 1e-18);
  EXPECT_NEAR(pi.integral()[2], 1.5e-3, 1e-16);
  // T = kp e + ki integral = (4 + 100 * 3e-5, -6 + 100 * -6e-5, 5 + 4 * 1.5e-3) = (4.003, -6.006, 5.006)
  EXPECT_NEAR(t[0], 4.003, kPiTol);
  EXPECT_NEAR(t[1], -6.006, kPiTol);
  EXPECT_NEAR(t[2], 5.006, kPiTol);

  // A zero error keeps the integral and gives ki * integral alone.
  const JointVector hold = pi.update(JointVector::Zero(), kDt);
  EXPECT_NEAR(hold[0], 100 * 3e-5, kPiTol);
  EXPECT_NEAR(hold[1], 100 * -6e-5, kPiTol);
  EXPECT_NEAR(hold[2], 4 * 1.5e-3, kPiTol);

  pi.reset();
  EXPECT_EQ(pi.integral(), JointVector::Zero());
}

TEST(VelocityPi, OutputSaturatesAtTorqueMax) {
  VelocityPi pi{VelocityPiConfig{}};
  // kp e = (400, -300, 100): clipped to (20, -20, 20).
  EXPECT_EQ(pi.update({1.0, -1.0, 10.0}, kDt), JointVector(20.0, -20.0, 20.0));

  VelocityPiConfig config;
  config.torque_max_Nm = {5.0, 1.0, 0.5};
  VelocityPi limited{config};
  EXPECT_EQ(limited.update({1.0, -1.0, 1.0}, 0.0), JointVector(5.0, -1.0, 0.5));
  // Just below the limit is untouched: 400 * 0.01 = 4 < 5.
  EXPECT_NEAR(limited.update({0.01, 0.0, 0.0}, 0.0)[0], 4.0, kPiTol);
}

// One joint with a slow P and a fast I, so that the output reaches saturation through the integral:
// kp = 10, ki = 100, T_max = 20. With e = 1.5: kp e = 15, and on tick k (0-based) the candidate integral is
// (k + 1) * 1.5 * 0.001, giving 15 + 0.15 (k + 1) N m: above 20 from k = 33 on. Clamping anti-windup
// therefore stops the integral at (20 - 15) / 100 = 0.05 on tick 33 (output exactly 20 N m) and
// leaves it there from tick 34 on.
VelocityPiConfig windupConfig() {
  VelocityPiConfig c;
  c.kp = {10.0, 10.0, 10.0};
  c.ki = {100.0, 100.0, 100.0};
  c.torque_max_Nm = JointVector::Constant(20.0);
  return c;
}

// The same law without anti-windup, for comparison.
struct NaivePi {
  double kp, ki, limit, integral = 0.0;
  double update(double e, double dt) {
    integral += e * dt;
    return std::clamp(kp * e + ki * integral, -limit, limit);
  }
};

TEST(VelocityPiAntiWindup, IntegratorStopsGrowingWhileSaturated) {
  VelocityPi pi{windupConfig()};
  const JointVector e{1.5, -1.5, 0.0};
  int frozen_at = -1;
  JointVector t = JointVector::Zero();
  for (int k = 0; k < 10000; ++k) {
    const double before = pi.integral()[0];
    t = pi.update(e, kDt);
    if (frozen_at < 0 && pi.integral()[0] == before) frozen_at = k;
    ASSERT_LE(t[0], 20.0);
    ASSERT_GE(t[1], -20.0);
  }
  EXPECT_EQ(frozen_at, 34);  // the tick after the unsaturated output first exceeded 20 N m
  // The integral stays where the output meets the limit (a naive integrator would be at 15).
  EXPECT_NEAR(pi.integral()[0], 0.05, 1e-15);
  EXPECT_NEAR(pi.integral()[1], -0.05, 1e-15);
  EXPECT_EQ(pi.integral()[2], 0.0);
  EXPECT_LE(pi.integral()[0], 0.05);  // never past kp e + ki I = T_max
  EXPECT_NEAR(t[0], 20.0, 1e-12);
  EXPECT_NEAR(t[1], -20.0, 1e-12);
}

TEST(VelocityPiAntiWindup, SaturatedFromTheFirstTickWithDefaultGains) {
  // Default joint 1: kp e = 400 * 1 = 400 N m >> 20: the integral never starts.
  VelocityPi pi{VelocityPiConfig{}};
  for (int k = 0; k < 5000; ++k) {
    ASSERT_EQ(pi.update({1.0, -1.0, 5.0}, kDt), JointVector(20.0, -20.0, 20.0));
  }
  EXPECT_EQ(pi.integral(), JointVector::Zero());
  // A small reversed error gives its P torque at once: 400 * -0.01 = -4.
  const JointVector t = pi.update({-0.01, 0.01, -0.1}, kDt);
  EXPECT_NEAR(t[0], -4.0 + 100 * -0.01 * kDt, kPiTol);
  EXPECT_NEAR(t[1], 3.0 + 100 * 0.01 * kDt, kPiTol);
  EXPECT_NEAR(t[2], -1.0 + 4 * -0.1 * kDt, kPiTol);
}

TEST(VelocityPiAntiWindup, LeavesSaturationPromptlyWhenTheErrorReverses) {
  const VelocityPiConfig config = windupConfig();
  VelocityPi pi{config};
  NaivePi naive{config.kp[0], config.ki[0], config.torque_max_Nm[0]};
  for (int k = 0; k < 10000; ++k) {  // 10 s pushing into the limit
    pi.update({1.5, 0.0, 0.0}, kDt);
    EXPECT_LE(naive.update(1.5, kDt), 20.0);
  }
  EXPECT_NEAR(naive.integral, 15.0, 1e-9);  // the naive integral wound up to 15 (ki I = 1500 N m)

  // Now the error reverses to -1.5: count the ticks until the torque turns negative.
  int pi_ticks = -1;
  int naive_ticks = -1;
  for (int k = 0; k < 20000 && (pi_ticks < 0 || naive_ticks < 0); ++k) {
    const double t = pi.update({-1.5, 0.0, 0.0}, kDt)[0];
    const double tn = naive.update(-1.5, kDt);
    if (pi_ticks < 0 && t < 0.0) pi_ticks = k + 1;
    if (naive_ticks < 0 && tn < 0.0) naive_ticks = k + 1;
  }
  // Anti-windup: -15 + 100 * (0.05 - 0.0015) = -10.15 N m on the very first tick.
  EXPECT_EQ(pi_ticks, 1);
  // Naive: 1500 - 15 - 0.15 k < 0 needs k > 9900 ticks (~9.9 s pushing the wrong way).
  EXPECT_GT(naive_ticks, 9000);
}

TEST(VelocityPiAntiWindup, IntegratesWhileSaturatedIfThatPullsOut) {
  // Start saturated high through the integral: initialize(20 N m, e = -1) puts I = (20 + 10) / 100 = 0.3.
  VelocityPi pi{windupConfig()};
  pi.initialize({20.0, 0.0, 0.0}, {-1.0, 0.0, 0.0});
  EXPECT_NEAR(pi.integral()[0], 0.3, 1e-15);
  // e = -0.5: unsaturated -5 + 100 * 0.2995 = 24.95 > 20, still saturated, but the error pulls the output
  // back, so the integral moves: 0.3 - 0.0005.
  const JointVector t = pi.update({-0.5, 0.0, 0.0}, kDt);
  EXPECT_EQ(t[0], 20.0);
  EXPECT_NEAR(pi.integral()[0], 0.2995, 1e-15);
}

TEST(VelocityPi, InitializeGivesTheRequestedTorqueNext) {
  VelocityPi pi{VelocityPiConfig{}};
  const JointVector torque{5.0, -3.0, 0.5};
  const JointVector e{0.01, 0.002, -0.03};
  pi.initialize(torque, e);
  // integral = (T - kp e) / ki = ((5 - 4) / 100, (-3 - 0.6) / 100, (0.5 + 0.3) / 4) = (0.01, -0.036, 0.2)
  EXPECT_NEAR(pi.integral()[0], 0.01, 1e-15);
  EXPECT_NEAR(pi.integral()[1], -0.036, 1e-15);
  EXPECT_NEAR(pi.integral()[2], 0.2, 1e-15);

  VelocityPi copy = pi;
  EXPECT_EQ(copy.integral(), pi.integral());
  // With dt = 0 the next output is the torque exactly (up to rounding).
  const JointVector exact = copy.update(e, 0.0);
  for (int i = 0; i < kNumJoints; ++i) EXPECT_NEAR(exact[i], torque[i], 1e-12) << "joint " << i;
  // With dt the integral moves by e dT first: the output is off by ki e dT at most.
  const JointVector next = pi.update(e, kDt);
  const JointVector ki = pi.config().ki;
  for (int i = 0; i < kNumJoints; ++i) {
    EXPECT_NEAR(next[i], torque[i], std::abs(ki[i] * e[i] * kDt) + 1e-12) << "joint " << i;
  }
}

TEST(VelocityPi, InitializeClampsToTorqueMax) {
  VelocityPi pi{VelocityPiConfig{}};
  pi.initialize({30.0, -25.0, 0.0}, JointVector::Zero());
  // integral = (20 - 0) / 100 = 0.2 and (-20) / 100 = -0.2: the integrator never holds more than T_max.
  EXPECT_NEAR(pi.integral()[0], 0.2, 1e-15);
  EXPECT_NEAR(pi.integral()[1], -0.2, 1e-15);
  const JointVector t = pi.update(JointVector::Zero(), kDt);
  EXPECT_NEAR(t[0], 20.0, 1e-12);
  EXPECT_NEAR(t[1], -20.0, 1e-12);
  EXPECT_NEAR(t[2], 0.0, 1e-12);
}

TEST(VelocityPi, InitializeWithZeroKiLeavesTheIntegralEmpty) {
  VelocityPiConfig config;
  config.ki = JointVector::Zero();
  VelocityPi pi{config};
  pi.initialize({5.0, 5.0, 5.0}, JointVector::Zero());
  EXPECT_EQ(pi.integral(), JointVector::Zero());
  EXPECT_TRUE(pi.update(JointVector::Zero(), kDt).allFinite());
}

}  // namespace
}  // namespace arm
