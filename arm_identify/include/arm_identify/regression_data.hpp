#pragma once
// The least-squares problem of a filtered recording: the base regressor Y_b stacked over the samples, and the
// torques beside it, both filtered the same way (FilteredMotion::filterLikeTheTorque).
#include <Eigen/Core>

#include "arm_identify/filtered_motion.hpp"
#include "arm_math/dynamics_regressor.hpp"

namespace arm {

struct RegressionData {
  Eigen::MatrixXd regressor;  // rows kNumJoints s + j (sample s, joint j), kBaseParameters columns
  Eigen::VectorXd torque_Nm;  // the same rows
  int samples() const { return static_cast<int>(regressor.rows()) / kNumJoints; }
};

// Every decimation-th tick of the motion's trimmed range.
RegressionData stackRegression(const FilteredMotion& motion, const DynamicsRegressor& regressor, int decimation);

}  // namespace arm
