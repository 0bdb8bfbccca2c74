// The whole estimation on the simulated plant with an encoder, noise and a tick of delay: fitted on one
// excitation, validated on another, the torque is predicted to under 3 % NRMS on every joint, and better the
// longer the run.
#include "arm_identify/torque_validation.hpp"

#include <gtest/gtest.h>

#include <cstdio>

#include "arm_identify/consistent_fit.hpp"
#include "simulated_runs.hpp"

namespace arm {
namespace {

struct Identified {
  BaseFit base;
  ConsistentFit consistent;
};

// The simulated plant holds each torque over the tick after its state.
FilterOptions heldTorque() {
  FilterOptions options;
  options.torque_lag_periods = 0.5;
  return options;
}

Identified identify(const Recording& run, const RigidBodyParams& prior) {
  Identified out;
  out.base = test::baseFitOf(run, prior, heldTorque());
  out.consistent = fitConsistentParameters(out.base, DynamicsRegressor(prior), prior);
  return out;
}

// The lecture's arm on the same lengths: what the user starts from.
RigidBodyParams prior() { return RigidBodyParams::lectureArm({0.2, 0.2, 0.02}, 0.5, 0.5, 0.5, 9.81); }

TEST(TorqueValidation, ExactParametersPredictExactDataExactly) {
  const RigidBodyParams arm = test::unusualArm();
  const TorqueValidation v = validateTorque(arm, test::exactRun(arm, test::excitation(11, 1)), FilterOptions{});
  EXPECT_GT(v.samples(), 5000);
  EXPECT_LT(v.nrms.maxCoeff(), 1e-7);
  ASSERT_EQ(v.predicted_Nm.size(), v.t_s.size());
  ASSERT_EQ(v.measured_Nm.size(), v.t_s.size());
}

TEST(TorqueValidation, UnderThreePercentOnASecondTrajectoryWithEncoderNoiseAndDelay) {
  const RigidBodyParams arm = test::unusualArm();
  const test::MeasurementNoise noise;
  test::MeasurementNoise validation_noise;
  validation_noise.seed = 99;
  const Recording validation = test::simulatedRun(arm, test::excitation(11, 2), validation_noise);
  const BaseParameters truth = DynamicsRegressor(arm).baseOf(arm);
  for (const int periods : {1, 2, 4}) {
    const Identified id = identify(test::simulatedRun(arm, test::excitation(7, periods), noise), prior());
    ASSERT_TRUE(id.base.ok()) << id.base.reason;
    ASSERT_TRUE(id.consistent.ok()) << id.consistent.reason;
    const TorqueValidation v = validateTorque(id.consistent.params, validation, heldTorque());
    for (int j = 0; j < kNumJoints; ++j) EXPECT_LT(v.nrms[j], 0.03) << "joint " << j + 1 << ", " << periods * 10 << " s";
    const double base_error = ((id.consistent.base - truth).cwiseAbs().array() / truth.cwiseAbs().array()).maxCoeff();
    std::printf("%2d s: validation NRMS %.4f %.4f %.4f, RMS %.2e %.2e %.2e N m; condition %.0f; worst base error "
                "%.3f; bounds met %zu\n",
                periods * 10, v.nrms[0], v.nrms[1], v.nrms[2], v.rms_Nm[0], v.rms_Nm[1], v.rms_Nm[2],
                id.base.condition_number, base_error, id.consistent.active_bounds.size());
  }
}

}  // namespace
}  // namespace arm
