#pragma once
// How well an excitation tells the base parameters apart: the condition number of the base regressor stacked
// over samples of one period. The columns that are zero for the arm whatever it does (without gravity, link 1's
// first moments) are left out: no excitation shows them, and the report names them.
#include <vector>

#include "arm_math/dynamics_regressor.hpp"
#include "arm_math/fourier_trajectory.hpp"

namespace arm {

// The base parameters (BaseParameter indices) whose regressor columns are zero at every state of this arm.
std::vector<int> unexcitedBaseParameters(const DynamicsRegressor& regressor);

class RegressorConditioning {
 public:
  explicit RegressorConditioning(const RigidBodyParams& shape);

  // sigma_max / sigma_min of the stacked regressor (kept columns), from the eigenvalues of Y'Y: accurate to
  // about eps cond^2, ample below 1e6. Infinite when a kept column is not excited.
  double conditionNumber(const FourierTrajectory& trajectory, int samples) const;
  const std::vector<int>& unexcited() const { return unexcited_; }
  const DynamicsRegressor& regressor() const { return regressor_; }

 private:
  DynamicsRegressor regressor_;
  std::vector<int> unexcited_;
  std::vector<int> kept_;
};

}  // namespace arm
