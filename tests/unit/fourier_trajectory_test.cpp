// FourierTrajectory: it starts at q_start, its analytic derivatives match central differences, it is periodic, it
// is at rest at its start after makeRestAtStart, and extremesOf bounds what it samples.
#include "arm_math/fourier_trajectory.hpp"

#include <gtest/gtest.h>

#include <random>

namespace arm {
namespace {

FourierTrajectory randomTrajectory(unsigned seed, int harmonics) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coefficient(-0.2, 0.2);
  FourierTrajectory t;
  t.base_frequency_hz = 0.3;
  t.harmonics = harmonics;
  t.periods = 2;
  t.q_start = {0.4, -0.7, 0.2};
  for (int i = 0; i < kNumJoints; ++i) {
    for (int l = 0; l < kMaxFourierHarmonics; ++l) {
      t.a[static_cast<size_t>(i)][static_cast<size_t>(l)] = coefficient(rng);
      t.b[static_cast<size_t>(i)][static_cast<size_t>(l)] = coefficient(rng);
    }
  }
  return t;
}

class FourierTrajectoryTest : public ::testing::TestWithParam<int> {};

TEST_P(FourierTrajectoryTest, StartsAtQStart) {
  const FourierTrajectory t = randomTrajectory(1, GetParam());
  EXPECT_LT((t.sample(0.0).position_rad - t.q_start).cwiseAbs().maxCoeff(), 1e-15);
}

TEST_P(FourierTrajectoryTest, DerivativesMatchCentralDifferences) {
  const FourierTrajectory t = randomTrajectory(2, GetParam());
  const double h = 1e-5;
  for (const double time : {0.0, 0.37, 1.9, 3.3}) {
    const FourierSample s = t.sample(time);
    const FourierSample before = t.sample(time - h);
    const FourierSample after = t.sample(time + h);
    const JointVector velocity = (after.position_rad - before.position_rad) / (2 * h);
    const JointVector acceleration = (after.velocity_rad_s - before.velocity_rad_s) / (2 * h);
    EXPECT_LT((velocity - s.velocity_rad_s).cwiseAbs().maxCoeff(), 1e-7) << "t " << time;
    EXPECT_LT((acceleration - s.acceleration_rad_s2).cwiseAbs().maxCoeff(), 1e-6) << "t " << time;
  }
}

TEST_P(FourierTrajectoryTest, IsPeriodic) {
  const FourierTrajectory t = randomTrajectory(3, GetParam());
  for (const double time : {0.0, 0.8, 2.1}) {
    const FourierSample s = t.sample(time);
    const FourierSample later = t.sample(time + t.period_s());
    EXPECT_LT((later.position_rad - s.position_rad).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((later.velocity_rad_s - s.velocity_rad_s).cwiseAbs().maxCoeff(), 1e-11);
    EXPECT_LT((later.acceleration_rad_s2 - s.acceleration_rad_s2).cwiseAbs().maxCoeff(), 1e-10);
  }
  const FourierSample end = t.sample(t.duration_s());
  EXPECT_LT((end.position_rad - t.q_start).cwiseAbs().maxCoeff(), 1e-12) << "it ends where it starts";
}

TEST_P(FourierTrajectoryTest, IsAtRestAtItsStartAndEndAfterMakeRestAtStart) {
  FourierTrajectory t = randomTrajectory(4, GetParam());
  const FourierTrajectory before = t;
  t.makeRestAtStart();
  EXPECT_LT(t.startSpeed(), 1e-14);
  EXPECT_LT(t.startAcceleration(), 1e-14);
  const FourierSample end = t.sample(t.duration_s());
  EXPECT_LT(end.velocity_rad_s.cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(end.acceleration_rad_s2.cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((t.sample(0.0).position_rad - t.q_start).cwiseAbs().maxCoeff(), 1e-15) << "still at q_start";
  // Coefficients past the harmonics are left as they were.
  for (size_t l = static_cast<size_t>(GetParam()); l < kMaxFourierHarmonics; ++l) {
    EXPECT_EQ(t.a[0][l], before.a[0][l]);
    EXPECT_EQ(t.b[2][l], before.b[2][l]);
  }
  // Already at rest: it stays as it is.
  const FourierTrajectory rested = t;
  t.makeRestAtStart();
  for (size_t l = 0; l < kMaxFourierHarmonics; ++l) EXPECT_NEAR(t.a[1][l], rested.a[1][l], 1e-15);
}

TEST_P(FourierTrajectoryTest, ExtremesBoundEverySampleAndAreReached) {
  const FourierTrajectory t = randomTrajectory(5, GetParam());
  const FourierExtremes e = extremesOf(t, 4000);
  JointVector min = t.q_start, max = t.q_start, speed = JointVector::Zero(), acceleration = JointVector::Zero();
  for (int k = 0; k <= 997; ++k) {
    const FourierSample s = t.sample(t.duration_s() * k / 997.0);
    min = min.cwiseMin(s.position_rad);
    max = max.cwiseMax(s.position_rad);
    speed = speed.cwiseMax(s.velocity_rad_s.cwiseAbs());
    acceleration = acceleration.cwiseMax(s.acceleration_rad_s2.cwiseAbs());
  }
  // Denser sampling finds what coarser sampling does (to the dense grid's own error), and not much more.
  for (int i = 0; i < kNumJoints; ++i) {
    EXPECT_LE(e.min_position_rad[i], min[i] + 1e-4);
    EXPECT_GE(e.max_position_rad[i], max[i] - 1e-4);
    EXPECT_GE(e.max_speed_rad_s[i], speed[i] * (1 - 1e-3));
    EXPECT_GE(e.max_acceleration_rad_s2[i], acceleration[i] * (1 - 1e-3));
    EXPECT_GT(e.min_position_rad[i], min[i] - 0.02);
    EXPECT_LT(e.max_position_rad[i], max[i] + 0.02);
  }
}

INSTANTIATE_TEST_SUITE_P(Harmonics, FourierTrajectoryTest, ::testing::Values(1, 3, kMaxFourierHarmonics));

TEST(FourierTrajectory, OneHarmonicAtRestIsStill) {
  // With one harmonic, sum_l l a_l = 0 leaves a = 0 and b = 0: the only trajectory at rest at its start is q_start.
  FourierTrajectory t = randomTrajectory(6, 1);
  t.makeRestAtStart();
  EXPECT_LT((t.sample(1.234).position_rad - t.q_start).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(FourierTrajectory, HarmonicsOutsideTheArraysAreNotRead) {
  FourierTrajectory t = randomTrajectory(7, kMaxFourierHarmonics);
  const FourierSample all = t.sample(0.9);
  t.harmonics = kMaxFourierHarmonics + 1;
  EXPECT_EQ(t.sample(0.9).position_rad, all.position_rad);
  t.harmonics = 0;
  t.makeRestAtStart();  // nothing to project: no division by zero
  EXPECT_EQ(t.sample(0.9).position_rad, t.q_start);
}

TEST(FourierTrajectory, DurationIsPeriodsOverTheBaseFrequency) {
  FourierTrajectory t;
  t.base_frequency_hz = 0.25;
  t.periods = 3;
  EXPECT_DOUBLE_EQ(t.period_s(), 4.0);
  EXPECT_DOUBLE_EQ(t.duration_s(), 12.0);
}

}  // namespace
}  // namespace arm
