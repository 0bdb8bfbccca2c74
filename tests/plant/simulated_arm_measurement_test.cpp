// SimulatedArm's measurements: encoder resolution quantises the positions, and seeded noise of the configured
// sigma leaves the truth alone.
#include "simulated_arm.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "arm_math/angles.hpp"
#include "simulated_arm_test_support.hpp"

namespace arm {
namespace {


// ---------------------------------------------------------------------------------------------
// Encoder resolution

TEST(SimulatedArm, EncoderCountsQuantiseThePositionsOnly) {
  const double count_rad = kTwoPi / 4096.0;
  SimulatedArm arm(simulatedArmConfig(configWith(plus(kSeed, "plant.encoder_counts_per_turn = 4096"))));
  SimulatedArm exact(simulatedArmConfig(configWith(kSeed)));
  int quantised = 0;
  for (int k = 0; k < 200; ++k) {
    driveOneTick(arm, torqueAt(k));
    driveOneTick(exact, torqueAt(k));
    expectSameState(arm.truth(), exact.truth(), atTick(k) + ": the encoders do not change the arm");
    for (int i = 0; i < kNumJoints; ++i) {
      const double measured = arm.measured().position_rad[i];
      const double truth = arm.truth().position_rad[i];
      const double counts = measured / count_rad;
      EXPECT_NEAR(counts, std::round(counts), 1e-9) << atTick(k) << ", joint " << i + 1 << ": " << measured;
      EXPECT_LE(std::abs(measured - truth), 0.5 * count_rad + 1e-15) << atTick(k) << ", joint " << i + 1;
      if (measured != truth) ++quantised;
      EXPECT_EQ(arm.measured().velocity_rad_s[i], arm.truth().velocity_rad_s[i]) << atTick(k);
    }
  }
  EXPECT_GT(quantised, 500) << "nearly every sample falls between two counts";
}

TEST(SimulatedArm, EncoderCountsHandNumbers) {
  // 4096 counts: one count is 1.5339807878856412e-3 rad. 0.3 rad is 195.57 counts, so it reads 196 counts;
  // -0.5 rad is -325.95 counts: -326; 0.8 rad is 521.52 counts: 522.
  SimulatedArm arm(simulatedArmConfig(configWith(plus(kSeed, "plant.encoder_counts_per_turn = 4096"))));
  const double count_rad = kTwoPi / 4096.0;
  EXPECT_DOUBLE_EQ(arm.measured().position_rad[0], 196 * count_rad);
  EXPECT_DOUBLE_EQ(arm.measured().position_rad[1], -326 * count_rad);
  EXPECT_DOUBLE_EQ(arm.measured().position_rad[2], 522 * count_rad);
}

// ---------------------------------------------------------------------------------------------
// Measurement noise

struct NoiseRun {
  std::vector<JointState> measured;
  std::vector<JointState> truth;
};

NoiseRun runNoisy(int seed, int ticks, double position_sigma, double velocity_sigma) {
  SimulatedArm arm(simulatedArmConfig(configWith({"plant.position_noise_rad = " + std::to_string(position_sigma),
                               "plant.velocity_noise_rad_s = " + std::to_string(velocity_sigma),
                               "plant.noise_seed = " + std::to_string(seed)})));
  NoiseRun run;
  run.measured.reserve(static_cast<size_t>(ticks));
  run.truth.reserve(static_cast<size_t>(ticks));
  for (int k = 0; k < ticks; ++k) {
    driveOneTick(arm, torqueAt(k));
    run.measured.push_back(arm.measured());
    run.truth.push_back(arm.truth());
  }
  return run;
}

TEST(SimulatedArm, NoiseIsTheSameForTheSameSeedAndDiffersForAnother) {
  const NoiseRun a = runNoisy(7, 1000, 1e-3, 2e-2);
  const NoiseRun b = runNoisy(7, 1000, 1e-3, 2e-2);
  const NoiseRun c = runNoisy(8, 1000, 1e-3, 2e-2);
  int same_as_other_seed = 0;
  for (size_t k = 0; k < a.measured.size(); ++k) {
    expectSameState(a.measured[k], b.measured[k], atTick(static_cast<int>(k)));
    expectSameState(a.truth[k], c.truth[k], atTick(static_cast<int>(k)) + ": the truth does not depend on the seed");
    for (int i = 0; i < kNumJoints; ++i) {
      if (a.measured[k].position_rad[i] == c.measured[k].position_rad[i]) ++same_as_other_seed;
      if (a.measured[k].velocity_rad_s[i] == c.measured[k].velocity_rad_s[i]) ++same_as_other_seed;
    }
    if (::testing::Test::HasFailure()) return;
  }
  EXPECT_EQ(same_as_other_seed, 0);
}

TEST(SimulatedArm, NoiseHasTheConfiguredSigmaAndLeavesTheTruthAlone) {
  constexpr int kTicks = 10000;
  const double position_sigma = 1e-3, velocity_sigma = 2e-2;
  const NoiseRun noisy = runNoisy(3, kTicks, position_sigma, velocity_sigma);
  const NoiseRun clean = runNoisy(3, kTicks, 0.0, 0.0);
  for (int i = 0; i < kNumJoints; ++i) {
    double sum_q = 0.0, sum_qq = 0.0, sum_w = 0.0, sum_ww = 0.0;
    for (int k = 0; k < kTicks; ++k) {
      const auto n = static_cast<size_t>(k);
      ASSERT_EQ(noisy.truth[n].position_rad[i], clean.truth[n].position_rad[i]) << atTick(k);
      ASSERT_EQ(noisy.truth[n].velocity_rad_s[i], clean.truth[n].velocity_rad_s[i]) << atTick(k);
      const double eq = noisy.measured[n].position_rad[i] - noisy.truth[n].position_rad[i];
      const double ew = noisy.measured[n].velocity_rad_s[i] - noisy.truth[n].velocity_rad_s[i];
      sum_q += eq;
      sum_qq += eq * eq;
      sum_w += ew;
      sum_ww += ew * ew;
    }
    const double mean_q = sum_q / kTicks, mean_w = sum_w / kTicks;
    const double std_q = std::sqrt((sum_qq - kTicks * mean_q * mean_q) / (kTicks - 1));
    const double std_w = std::sqrt((sum_ww - kTicks * mean_w * mean_w) / (kTicks - 1));
    EXPECT_NEAR(std_q, position_sigma, 0.05 * position_sigma) << "joint " << i + 1;
    EXPECT_NEAR(std_w, velocity_sigma, 0.05 * velocity_sigma) << "joint " << i + 1;
    // Unbiased: the mean of 10000 samples is within 4 standard errors (4 sigma / 100) of zero.
    EXPECT_NEAR(mean_q, 0.0, 0.04 * position_sigma) << "joint " << i + 1;
    EXPECT_NEAR(mean_w, 0.0, 0.04 * velocity_sigma) << "joint " << i + 1;
  }
}

TEST(SimulatedArm, PositionNoiseAloneLeavesTheVelocityExact) {
  const NoiseRun run = runNoisy(5, 100, 1e-3, 0.0);
  for (size_t k = 0; k < run.measured.size(); ++k) {
    EXPECT_EQ(run.measured[k].velocity_rad_s, run.truth[k].velocity_rad_s);
    EXPECT_NE(run.measured[k].position_rad, run.truth[k].position_rad);
  }
}

}  // namespace
}  // namespace arm
