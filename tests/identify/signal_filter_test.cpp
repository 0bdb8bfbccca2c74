// The zero-phase low-pass and the grid: the excitation's band passes with no delay and no loss, what lies well
// above the cutoff is gone, the ends keep their level, and lost ticks are interpolated over.
#include "arm_identify/signal_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "arm_math/angles.hpp"

namespace arm {
namespace {

constexpr double kPeriod = 1e-3;

std::vector<double> sampled(int n, double (*f)(double)) {
  std::vector<double> x(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) x[static_cast<size_t>(k)] = f(k * kPeriod);
  return x;
}

double excitationBand(double t) { return 0.7 * std::sin(kTwoPi * 0.5 * t + 0.3) + 0.2 * std::cos(kTwoPi * 0.1 * t); }
double withHum(double t) { return excitationBand(t) + 0.05 * std::sin(kTwoPi * 100.0 * t); }

TEST(ZeroPhaseLowPass, PassesTheExcitationBandWithoutDelayOrLossAndRemovesWhatLiesFarAbove) {
  const ZeroPhaseLowPass filter(5.0, kPeriod);
  std::vector<double> x = sampled(20000, withHum);
  filter.apply(x);
  const std::vector<double> clean = sampled(20000, excitationBand);
  double worst = 0.0;
  for (int k = filter.edgeTicks(); k < 20000 - filter.edgeTicks(); ++k) {
    worst = std::max(worst, std::abs(x[static_cast<size_t>(k)] - clean[static_cast<size_t>(k)]));
  }
  // 100 Hz at a 5 Hz cutoff, twice through 4th order: (1/20)^8, 4e-11 of the hum's 0.05; what is left is the
  // ends' start, below 1e-7 of the signal's 0.9 past the edge ticks.
  EXPECT_LT(worst, 1e-7);
}

TEST(ZeroPhaseLowPass, KeepsTheLevelAndSlopeAtBothEnds) {
  const ZeroPhaseLowPass filter(5.0, kPeriod);
  std::vector<double> ramp = sampled(3000, [](double t) { return 1.5 + 0.4 * t; });
  filter.apply(ramp);
  EXPECT_NEAR(ramp.front(), 1.5, 1e-6);
  EXPECT_NEAR(ramp.back(), 1.5 + 0.4 * 2.999, 1e-6);
  EXPECT_NEAR(ramp[1500], 1.5 + 0.4 * 1.5, 1e-12);
}

TEST(Derivative, FivePointsAreExactToTheExcitationsPrecision) {
  const std::vector<double> x = sampled(5000, excitationBand);
  const std::vector<double> d = derivative(x, kPeriod);
  for (int k = 2; k < 4998; k += 97) {
    const double t = k * kPeriod;
    const double exact = 0.7 * kTwoPi * 0.5 * std::cos(kTwoPi * 0.5 * t + 0.3) - 0.2 * kTwoPi * 0.1 * std::sin(kTwoPi * 0.1 * t);
    EXPECT_NEAR(d[static_cast<size_t>(k)], exact, 1e-9);
  }
}

TEST(ResampleUniform, FillsALostTickAndEvensAJitteredClock) {
  Recording r;
  for (int k = 0; k < 10; ++k) {
    if (k == 4) continue;  // lost
    RecordedTick tick;
    tick.t_s = 2.0 + k * kPeriod + (k % 2 ? 1e-5 : -1e-5);
    tick.position_rad = JointVector::Constant(3.0 * tick.t_s);
    tick.velocity_rad_s = JointVector::Constant(-tick.t_s);
    tick.torque_Nm = JointVector::Constant(tick.t_s + 1.0);
    r.push_back(tick);
  }
  const Recording grid = resampleUniform(r, kPeriod);
  ASSERT_EQ(grid.size(), 10u);
  for (size_t k = 0; k + 1 < grid.size(); ++k) {
    const double t = grid[k].t_s;
    EXPECT_NEAR(t, grid.front().t_s + static_cast<double>(k) * kPeriod, 1e-12);
    EXPECT_NEAR(grid[k].position_rad[1], 3.0 * t, 1e-12);  // linear data: interpolation is exact
    EXPECT_NEAR(grid[k].velocity_rad_s[2], -t, 1e-12);
    EXPECT_NEAR(grid[k].torque_Nm[0], t + 1.0, 1e-12);
  }
}

}  // namespace
}  // namespace arm
