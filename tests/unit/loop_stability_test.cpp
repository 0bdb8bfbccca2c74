// Stability of one joint's discrete velocity loop with whole ticks of delay (arm_math/loop_stability.hpp):
//   w(k+1) = pole w(k) + G u(k - d),   u(k) = kp e(k) + ki I(k),   I(k) = I(k-1) + dT e(k),   e = w_ref - w.
// Checked against hand-derived limits for a P loop on an integrator, against the lecture's seed gains
// (DESIGN.md "The physical arm"), and against a direct simulation of the recurrence itself.
#include "arm_math/loop_stability.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <numbers>

namespace arm {
namespace {

// A pure P loop on an integrator: pole 1, ki 0, G 1, so that the loop gain K is kp.
VelocityLoop integratorP(double kp, int delay_ticks) {
  VelocityLoop loop;
  loop.plant_gain = 1.0;
  loop.plant_pole = 1.0;
  loop.kp = kp;
  loop.ki = 0.0;
  loop.delay_ticks = delay_ticks;
  return loop;
}

// The lecture's joint i on the seed model at dT = 1 ms: G = dT / (M L), pole = 1 - b L dT / M, with the lumped
// masses M = (1.5, 1.0, 0.5) kg, L = (0.2, 0.2, 0.02) m, b = 0.8 and the velocity PI (400, 100), (300, 100),
// (10, 4). The loop gains K = kp dT / (M L) are 400e-3 / 0.3 = 1.333, 300e-3 / 0.2 = 1.5 and 10e-3 / 0.01 = 1.0.
VelocityLoop seedJoint(int joint, int delay_ticks) {
  constexpr double kMass[] = {1.5, 1.0, 0.5};
  constexpr double kLength[] = {0.2, 0.2, 0.02};
  constexpr double kKp[] = {400.0, 300.0, 10.0};
  constexpr double kKi[] = {100.0, 100.0, 4.0};
  constexpr double kDt = 0.001;
  constexpr double kB = 0.8;
  const auto i = static_cast<size_t>(joint);
  VelocityLoop loop;
  loop.period_s = kDt;
  loop.plant_gain = kDt / (kMass[i] * kLength[i]);
  loop.plant_pole = 1.0 - kB * kLength[i] * kDt / kMass[i];
  loop.kp = kKp[i];
  loop.ki = kKi[i];
  loop.delay_ticks = delay_ticks;
  return loop;
}

VelocityLoop scaled(VelocityLoop loop, double s) {
  loop.kp *= s;
  loop.ki *= s;
  return loop;
}

// The recurrence itself, ticked: w_ref = 0, starting from w = 1 with the integrator empty and no command
// yet in the delay line. Returns the largest |w| over the last `window` ticks of `ticks`, or |w| as soon as it
// passes kGrown.
constexpr double kGrown = 1e9;
double simulate(const VelocityLoop& loop, int ticks, int window) {
  double w = 1.0;
  double integral = 0.0;
  std::deque<double> in_flight(static_cast<size_t>(loop.delay_ticks), 0.0);  // u(k-d) ... u(k-1)
  double late_peak = 0.0;
  for (int k = 0; k < ticks; ++k) {
    const double e = -w;
    integral += loop.period_s * e;
    in_flight.push_back(loop.kp * e + loop.ki * integral);
    const double u_applied = in_flight.front();  // u(k - d)
    in_flight.pop_front();
    w = loop.plant_pole * w + loop.plant_gain * u_applied;
    if (std::abs(w) > kGrown) return std::abs(w);  // grown past doubt; stop before it overflows
    if (k >= ticks - window) late_peak = std::max(late_peak, std::abs(w));
  }
  return late_peak;
}

// ---------------------------------------------------------------------------------------------
// P on an integrator: z^d (z - 1) + K = 0.
//   d = 0: z = 1 - K, stable for 0 < K < 2.
//   d = 1: z^2 - z + K; complex roots for K > 1/4 with |z|^2 = K, so the limit is K = 1.
//   d = 2: z^3 - z^2 + K; at the limit a root is z = e^(i phi) with e^(2 i phi) (e^(i phi) - 1) = -K. Since
//          |e^(i phi) - 1| = 2 sin(phi / 2) and arg(e^(i phi) - 1) = (pi + phi) / 2, the phase condition
//          2 phi + (pi + phi) / 2 = pi gives phi = pi / 5, and K = 2 sin(pi / 10) = 0.618.

TEST(LoopStability, PLoopOnAnIntegratorHandDerivedLimits) {
  EXPECT_NEAR(loopGainLimit(integratorP(0.5, 0)), 2.0, 1e-6);
  EXPECT_NEAR(loopGainLimit(integratorP(0.5, 1)), 1.0, 1e-6);
  EXPECT_NEAR(loopGainLimit(integratorP(0.5, 2)), 2.0 * std::sin(std::numbers::pi / 10.0), 1e-6);
  EXPECT_NEAR(2.0 * std::sin(std::numbers::pi / 10.0), 0.618034, 1e-6);
  // The limit does not depend on the gain the search starts from, even an unstable one.
  EXPECT_NEAR(loopGainLimit(integratorP(5.0, 1)), 1.0, 1e-6);
  EXPECT_NEAR(loopGainLimit(integratorP(1e-3, 2)), 2.0 * std::sin(std::numbers::pi / 10.0), 1e-6);
}

TEST(LoopStability, PLoopOnAnIntegratorSpectralRadius) {
  // d = 0: the one pole is 1 - K.
  EXPECT_NEAR(spectralRadius(integratorP(0.5, 0)), 0.5, 1e-12);
  EXPECT_NEAR(spectralRadius(integratorP(1.5, 0)), 0.5, 1e-12);
  EXPECT_NEAR(spectralRadius(integratorP(2.5, 0)), 1.5, 1e-12);
  // d = 1, K > 1/4: |z| = sqrt(K).
  EXPECT_NEAR(spectralRadius(integratorP(0.81, 1)), 0.9, 1e-12);
  EXPECT_NEAR(spectralRadius(integratorP(1.21, 1)), 1.1, 1e-12);
  EXPECT_TRUE(isStable(integratorP(0.99, 1)));
  EXPECT_FALSE(isStable(integratorP(1.01, 1)));
  EXPECT_TRUE(isStable(integratorP(0.61, 2)));
  EXPECT_FALSE(isStable(integratorP(0.63, 2)));
  EXPECT_EQ(loopGainLimit(integratorP(0.0, 1)), 0.0);  // no gain, no limit to report
}

// ---------------------------------------------------------------------------------------------
// The lecture's gains on the seed model.

TEST(LoopStability, SeedLoopGainsAreTheLecturesNumbers) {
  EXPECT_NEAR(seedJoint(0, 0).loopGain(), 4.0 / 3.0, 1e-12);
  EXPECT_NEAR(seedJoint(1, 0).loopGain(), 1.5, 1e-12);
  EXPECT_NEAR(seedJoint(2, 0).loopGain(), 1.0, 1e-12);
}

TEST(LoopStability, SeedGainsAreStableWithoutDelayAndJoints1And2UnstableWithOneTick) {
  for (int joint = 0; joint < 3; ++joint) {
    EXPECT_TRUE(isStable(seedJoint(joint, 0))) << "joint " << joint + 1 << " radius "
                                              << spectralRadius(seedJoint(joint, 0));
    EXPECT_GT(loopGainLimit(seedJoint(joint, 0)), seedJoint(joint, 0).loopGain()) << "joint " << joint + 1;
  }
  for (int joint = 0; joint < 2; ++joint) {
    EXPECT_FALSE(isStable(seedJoint(joint, 1))) << "joint " << joint + 1;
    EXPECT_LT(loopGainLimit(seedJoint(joint, 1)), seedJoint(joint, 1).loopGain()) << "joint " << joint + 1;
    EXPECT_FALSE(isStable(seedJoint(joint, 2))) << "joint " << joint + 1;
  }
}

// Joint 3 sits at K = 1.0, exactly the P loop's one-tick limit. What the maths gives:
//   - as a P loop (ki = 0) the poles are the roots of z^2 - pole z + K, whose product is K = 1: both on the unit
//     circle whatever the damping, so exactly marginal (not stable: the check is |z| < 1);
//   - the integral (ki dT G = 4e-4) pushes them out to |z| = 1.0002: unstable, with a limit of K = 0.9996. The
//     oscillation grows by 0.02 % a tick, e^2 in 10 s: slow, but it never settles.
TEST(LoopStability, SeedJoint3IsJustUnstableWithOneTick) {
  const VelocityLoop j3 = seedJoint(2, 1);
  EXPECT_GT(spectralRadius(j3), 1.0);
  EXPECT_LT(spectralRadius(j3), 1.001);
  EXPECT_NEAR(spectralRadius(j3), 1.0002, 1e-5);
  EXPECT_FALSE(isStable(j3));
  EXPECT_LT(loopGainLimit(j3), 1.0);
  EXPECT_GT(loopGainLimit(j3), 0.999);
  VelocityLoop p_only = j3;
  p_only.ki = 0.0;
  EXPECT_NEAR(spectralRadius(p_only), 1.0, 1e-9);
  // The recurrence agrees: the gains as configured grow, slowly, and 0.1 % less gain decays.
  EXPECT_GT(simulate(j3, 60000, 1000), 10.0);
  EXPECT_LT(simulate(scaled(j3, 0.999 * loopGainLimit(j3)), 60000, 1000), 0.1);
  // Two ticks are clearly unstable for every joint.
  EXPECT_GT(spectralRadius(seedJoint(2, 2)), 1.1);
}

// ---------------------------------------------------------------------------------------------
// The recurrence itself at 0.9 and 1.1 times the computed limit: an independent check of the polynomial.

TEST(LoopStability, SimulationDecaysBelowTheLimitAndGrowsAbove) {
  struct Case {
    const char* name;
    VelocityLoop loop;
  };
  const Case cases[] = {{"P, 0 ticks", integratorP(0.5, 0)},       {"P, 1 tick", integratorP(0.5, 1)},
                        {"P, 2 ticks", integratorP(0.5, 2)},       {"seed joint 1, 0 ticks", seedJoint(0, 0)},
                        {"seed joint 1, 1 tick", seedJoint(0, 1)},  {"seed joint 2, 0 ticks", seedJoint(1, 0)},
                        {"seed joint 2, 2 ticks", seedJoint(1, 2)}, {"seed joint 3, 0 ticks", seedJoint(2, 0)},
                        {"seed joint 3, 1 tick", seedJoint(2, 1)},  {"seed joint 3, 2 ticks", seedJoint(2, 2)}};
  for (const Case& c : cases) {
    const double limit = loopGainLimit(c.loop);
    const double gain = c.loop.loopGain();
    const VelocityLoop below = scaled(c.loop, 0.9 * limit / gain);
    const VelocityLoop above = scaled(c.loop, 1.1 * limit / gain);
    ASSERT_NEAR(below.loopGain(), 0.9 * limit, 1e-12) << c.name;
    // 20 s at 1 kHz. Below the limit the slowest mode (the integrator's, |z| about 0.9997) has decayed by e^-5 or
    // more; above it the oscillation grows by 2.8 % a tick or more and passes 1e6 within 500 ticks.
    EXPECT_LT(simulate(below, 20000, 1000), 0.01) << c.name << ": limit " << limit;
    EXPECT_GT(simulate(above, 20000, 1000), 1e6) << c.name << ": limit " << limit;
    EXPECT_TRUE(isStable(below)) << c.name;
    EXPECT_FALSE(isStable(above)) << c.name;
  }
}

}  // namespace
}  // namespace arm
