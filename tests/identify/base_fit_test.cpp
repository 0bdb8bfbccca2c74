// The base parameters by weighted least squares: recovered from exact data of an arm unlike the defaults, and a
// recording that cannot show them all is a clear error that names what it does not excite.
#include "arm_identify/base_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "arm_identify/consistent_fit.hpp"
#include "arm_identify/excitation_conditioning.hpp"
#include "arm_identify/regression_data.hpp"
#include "simulated_runs.hpp"

namespace arm {
namespace {

double worstRelativeError(const BaseParameters& fitted, const BaseParameters& truth) {
  return ((fitted - truth).cwiseAbs().array() / truth.cwiseAbs().array()).maxCoeff();
}

TEST(BaseFit, RecoversTheBaseParametersOfExactDataThroughTheFilter) {
  const RigidBodyParams arm = test::unusualArm();
  const BaseFit fit = test::baseFitOf(test::exactRun(arm, test::excitation(7, 2)), arm);
  ASSERT_TRUE(fit.ok()) << fit.reason;
  EXPECT_EQ(fit.rank, kBaseParameters);
  const BaseParameters truth = DynamicsRegressor(arm).baseOf(arm);
  const double error = worstRelativeError(fit.beta, truth);
  EXPECT_LT(error, 1e-6);
  std::printf("exact data, 20 s through the filter: worst relative error %.2e, condition number %.1f\n", error,
              fit.condition_number);
  EXPECT_GT(fit.condition_number, 1.0);
  EXPECT_TRUE(fit.poorly_determined.empty());
}

TEST(BaseFit, RecoversThemUnfilteredToo) {
  const RigidBodyParams arm = test::unusualArm();
  FilterOptions raw;
  raw.enabled = false;
  const BaseFit fit = test::baseFitOf(test::exactRun(arm, test::excitation(7, 1)), arm, raw);
  ASSERT_TRUE(fit.ok()) << fit.reason;
  EXPECT_LT(worstRelativeError(fit.beta, DynamicsRegressor(arm).baseOf(arm)), 1e-6);
}

TEST(BaseFit, AJointThatNeverMovesIsNamedAndNoParametersAreGiven) {
  const RigidBodyParams arm = test::unusualArm();
  FourierTrajectory locked = test::excitation(7, 1);
  locked.a[2].fill(0.0);
  locked.b[2].fill(0.0);
  const BaseFit fit = test::baseFitOf(test::exactRun(arm, locked), arm);
  ASSERT_FALSE(fit.ok());
  EXPECT_EQ(fit.error, BaseFitError::Singular);
  EXPECT_EQ(fit.not_excited, (std::vector<int>{kBaseArmature3, kBaseViscous1 + 2, kBaseCoulomb1 + 2}));
  EXPECT_EQ(fit.reason, "singular fit: the recording does not excite J3 [kg m^2], fv3 [N m s/rad], fc3 [N m] (a joint "
                        "that does not move, or moves too little, shows neither its inertia nor its friction); record "
                        "an excitation that moves every joint");
  EXPECT_EQ(fit.beta, BaseParameters::Zero());
}

TEST(BaseFit, AnArmAtRestShowsOnlyItsWeight) {
  const RigidBodyParams arm = test::unusualArm();
  FourierTrajectory still = test::excitation(7, 1);
  for (auto& joint : still.a) joint.fill(0.0);
  for (auto& joint : still.b) joint.fill(0.0);
  const BaseFit fit = test::baseFitOf(test::exactRun(arm, still), arm);
  ASSERT_FALSE(fit.ok());
  EXPECT_EQ(fit.error, BaseFitError::Singular);
  // Held still, the torques are three constants: three of the six moments and every inertia and friction are lost.
  EXPECT_EQ(fit.not_excited.size(), static_cast<size_t>(kBaseParameters - kNumJoints));
  EXPECT_NE(fit.reason.find("I1 + (m2+m3) L1^2 + J1 [kg m^2], I2 + m3 L2^2 [kg m^2], I3 [kg m^2]"), std::string::npos)
      << fit.reason;
}

TEST(BaseFit, TooShortARecordingIsAnError) {
  const RegressionData data{Eigen::MatrixXd::Zero(30, kBaseParameters), Eigen::VectorXd::Zero(30)};
  const BaseFit fit = fitBaseParameters(data);
  EXPECT_EQ(fit.error, BaseFitError::TooFewSamples);
  EXPECT_EQ(fit.reason, "only 10 samples to fit 17 base parameters");
}

}  // namespace
}  // namespace arm

namespace arm {
namespace {

// A horizontal arm: no motion shows link 1's two moments. Given the prior, they keep its values and everything
// else is fitted (to 1e-5: I3 and J3 come out 2e-6 apart without gravity, 1e-7 with it); the consistent fit then
// stands on them as on data. Without the prior the fit is singular.
TEST(BaseFit, AHorizontalArmKeepsWhatNoMotionShowsFromThePrior) {
  RigidBodyParams arm = test::unusualArm();
  arm.gravity_m_s2 = 0.0;
  RigidBodyParams prior = RigidBodyParams::lectureArm(arm.link_lengths_m, 0.5, 0.5, 0.5, 0.0);
  const DynamicsRegressor regressor(arm);
  const Recording run = test::exactRun(arm, test::excitation(7, 2));
  const FilterOptions filter;
  const RegressionData data = stackRegression(filterMotion(run, filter), regressor, filter.decimation);
  EXPECT_FALSE(fitBaseParameters(data).ok()) << "without the prior, nothing says what the moments are";

  BaseFitOptions options;
  options.prior = regressor.baseOf(prior);
  options.unseen_by_any_motion = unexcitedBaseParameters(regressor);
  ASSERT_EQ(options.unseen_by_any_motion, (std::vector<int>{kBaseMomentX1, kBaseMomentY1}));
  const BaseFit fit = fitBaseParameters(data, options);
  ASSERT_TRUE(fit.ok()) << fit.reason;
  EXPECT_EQ(fit.from_prior, (std::vector<int>{kBaseMomentX1, kBaseMomentY1}));
  EXPECT_EQ(fit.not_excited, fit.from_prior);
  const BaseParameters truth = regressor.baseOf(arm);
  for (int c = 0; c < kBaseParameters; ++c) {
    if (c == kBaseMomentX1 || c == kBaseMomentY1) {
      EXPECT_EQ(fit.beta[c], (*options.prior)[c]) << baseParameterName(c);
      EXPECT_TRUE(std::isnan(fit.std_dev[c])) << baseParameterName(c);
    } else {
      EXPECT_NEAR(fit.beta[c], truth[c], 1e-5 * std::abs(truth[c])) << baseParameterName(c);
    }
  }
  EXPECT_TRUE(std::isfinite(fit.condition_number));

  const ConsistentFit consistent = fitConsistentParameters(fit, regressor, prior);
  ASSERT_TRUE(consistent.ok()) << consistent.reason;
  for (int c = 0; c < kBaseParameters; ++c) {
    EXPECT_NEAR(consistent.base[c], fit.beta[c], 1e-5 * std::abs(fit.beta[c]) + 1e-9) << baseParameterName(c);
  }
}

// Pinning is only for what no motion shows: a joint that does not move is still an error, prior or not.
TEST(BaseFit, APriorDoesNotHideAJointThatDidNotMove) {
  const RigidBodyParams arm = test::unusualArm();
  FourierTrajectory locked = test::excitation(7, 1);
  locked.a[2].fill(0.0);
  locked.b[2].fill(0.0);
  const DynamicsRegressor regressor(arm);
  const FilterOptions filter;
  BaseFitOptions options;
  options.prior = regressor.baseOf(arm);
  options.unseen_by_any_motion = unexcitedBaseParameters(regressor);
  const BaseFit fit = fitBaseParameters(
      stackRegression(filterMotion(test::exactRun(arm, locked), filter), regressor, filter.decimation), options);
  EXPECT_EQ(fit.error, BaseFitError::Singular);
  EXPECT_TRUE(fit.from_prior.empty());
}

}  // namespace
}  // namespace arm
