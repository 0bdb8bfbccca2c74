#include "arm_identify/excitation_conditioning.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>

namespace arm {

std::vector<int> unexcitedBaseParameters(const DynamicsRegressor& regressor) {
  // A column zero at these spread-out states, each joint moving and accelerating, is zero at every state: the
  // closed-form columns are sums of products of sines, cosines, speeds and accelerations.
  Eigen::Matrix<double, kBaseParameters, 1> column_size = Eigen::Matrix<double, kBaseParameters, 1>::Zero();
  for (int k = 0; k < 7; ++k) {
    const JointVector q(0.3 + 0.7 * k, -1.1 + 0.9 * k, 2.0 - 0.6 * k);
    const JointVector w(0.5 - 0.3 * k, 1.2 + 0.2 * k, -0.8 + 0.4 * k);
    const JointVector a(-1.0 + 0.5 * k, 0.7 - 0.2 * k, 1.5 - 0.3 * k);
    column_size = column_size.cwiseMax(regressor.base(q, w, a).cwiseAbs().colwise().maxCoeff().transpose());
  }
  std::vector<int> unexcited;
  for (int c = 0; c < kBaseParameters; ++c) {
    if (column_size[c] <= 1e-12 * column_size.maxCoeff()) unexcited.push_back(c);
  }
  return unexcited;
}

RegressorConditioning::RegressorConditioning(const RigidBodyParams& shape)
    : regressor_(shape), unexcited_(unexcitedBaseParameters(regressor_)) {
  for (int c = 0; c < kBaseParameters; ++c) {
    bool excluded = false;
    for (int u : unexcited_) excluded = excluded || u == c;
    if (!excluded) kept_.push_back(c);
  }
}

double RegressorConditioning::conditionNumber(const FourierTrajectory& trajectory, int samples) const {
  using Gram = Eigen::Matrix<double, kBaseParameters, kBaseParameters>;
  Gram gram = Gram::Zero();
  for (int k = 0; k < samples; ++k) {
    const FourierSample s = trajectory.sample(trajectory.period_s() * k / samples);
    const BaseRegressor y = regressor_.base(s.position_rad, s.velocity_rad_s, s.acceleration_rad_s2);
    gram.noalias() += y.transpose() * y;
  }
  const auto n = static_cast<Eigen::Index>(kept_.size());
  Eigen::MatrixXd kept(n, n);
  for (Eigen::Index r = 0; r < n; ++r) {
    for (Eigen::Index c = 0; c < n; ++c)
      kept(r, c) = gram(kept_[static_cast<size_t>(r)], kept_[static_cast<size_t>(c)]);
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(kept, Eigen::EigenvaluesOnly);
  const double smallest = eigen.eigenvalues().minCoeff(), largest = eigen.eigenvalues().maxCoeff();
  if (!(smallest > 0.0) || !std::isfinite(largest)) return std::numeric_limits<double>::infinity();
  return std::sqrt(largest / smallest);
}

}  // namespace arm
