// The base parameters by weighted least squares: recovered from exact data of an arm unlike the defaults, and a
// recording that cannot show them all is a clear error that names what it does not excite.
#include "arm_identify/base_fit.hpp"

#include <gtest/gtest.h>

#include <cstdio>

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
