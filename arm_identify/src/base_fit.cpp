#include "arm_identify/base_fit.hpp"

#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>

namespace arm {

namespace {

using Square = Eigen::Matrix<double, kBaseParameters, kBaseParameters>;

// A least-squares solve on columns scaled to unit norm (their units differ by orders of magnitude), by a
// column-pivoting QR that reveals the rank.
struct ScaledSolve {
  Eigen::VectorXd column_norm;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr;
  ScaledSolve(const Eigen::MatrixXd& y, const BaseFitOptions& options, std::vector<bool>& unexcited) {
    column_norm = y.colwise().norm().transpose();
    const double rows = static_cast<double>(y.rows());
    Eigen::MatrixXd scaled = y;
    for (int c = 0; c < kBaseParameters; ++c) {
      unexcited[static_cast<size_t>(c)] = column_norm[c] / std::sqrt(rows) < options.unexcited_column_rms;
      if (unexcited[static_cast<size_t>(c)]) {
        scaled.col(c).setZero();
        column_norm[c] = 1.0;
      } else {
        scaled.col(c) /= column_norm[c];
      }
    }
    qr.setThreshold(options.rank_tolerance);
    qr.compute(scaled);
  }
  BaseParameters solve(const Eigen::VectorXd& tau) const {
    return (qr.solve(tau).array() / column_norm.array()).matrix();
  }
  // R P' N (N the column norms): the upper factor in the columns' own units, Y = Q U, so that Y'Y = U'U.
  Square unscaledFactor() const {
    const Square r = qr.matrixR().topLeftCorner(kBaseParameters, kBaseParameters).triangularView<Eigen::Upper>();
    Square u = r * qr.colsPermutation().transpose();
    for (int c = 0; c < kBaseParameters; ++c) u.col(c) *= column_norm[c];
    return u;
  }
};

std::string notExcitedReason(const std::vector<int>& not_excited) {
  std::string text = "singular fit: the recording does not excite ";
  for (size_t i = 0; i < not_excited.size(); ++i) {
    text += (i == 0 ? "" : ", ") + std::string(baseParameterName(not_excited[i]));
  }
  return text + " (a joint that does not move, or moves too little, shows neither its inertia nor its friction); "
                "record an excitation that moves every joint";
}

}  // namespace

BaseFit fitBaseParameters(const RegressionData& data, const BaseFitOptions& options) {
  BaseFit fit;
  fit.samples = data.samples();
  const int rows = static_cast<int>(data.regressor.rows());
  if (rows <= 2 * kBaseParameters) {
    fit.error = BaseFitError::TooFewSamples;
    fit.reason = "only " + std::to_string(fit.samples) + " samples to fit " + std::to_string(kBaseParameters) +
                 " base parameters";
    return fit;
  }
  std::vector<bool> unexcited(kBaseParameters, false);
  const ScaledSolve ordinary(data.regressor, options, unexcited);
  fit.rank = static_cast<int>(ordinary.qr.rank());
  // The recording misses only what no motion could show: those keep the prior's values.
  const auto unseen = [&options](int c) {
    return std::find(options.unseen_by_any_motion.begin(), options.unseen_by_any_motion.end(), c) !=
           options.unseen_by_any_motion.end();
  };
  int zero_columns = 0;
  bool only_unseen = true;
  for (int c = 0; c < kBaseParameters; ++c) {
    if (!unexcited[static_cast<size_t>(c)]) continue;
    ++zero_columns;
    only_unseen = only_unseen && unseen(c);
  }
  const bool pin_to_prior =
      options.prior.has_value() && zero_columns > 0 && only_unseen && fit.rank + zero_columns == kBaseParameters;
  if (pin_to_prior) {
    for (int c = 0; c < kBaseParameters; ++c) {
      if (unexcited[static_cast<size_t>(c)]) fit.from_prior.push_back(c);
    }
    fit.not_excited = fit.from_prior;
  }
  if (fit.rank < kBaseParameters && !pin_to_prior) {
    // The unexcited columns, then the pivots the QR put last: the ones that depend on the others.
    for (int c = 0; c < kBaseParameters; ++c) {
      if (unexcited[static_cast<size_t>(c)]) fit.not_excited.push_back(c);
    }
    for (int p = fit.rank; p < kBaseParameters; ++p) {
      const int c = ordinary.qr.colsPermutation().indices()[p];
      if (!unexcited[static_cast<size_t>(c)]) fit.not_excited.push_back(c);
    }
    std::sort(fit.not_excited.begin(), fit.not_excited.end());
    fit.error = BaseFitError::Singular;
    fit.reason = notExcitedReason(fit.not_excited);
    return fit;
  }

  // Each joint's noise from the ordinary fit's residual, floored so that exact data do not divide by zero.
  const Eigen::VectorXd residual = data.torque_Nm - data.regressor * ordinary.solve(data.torque_Nm);
  const double per_joint_dof = std::max(1.0, fit.samples - static_cast<double>(kBaseParameters) / kNumJoints);
  Eigen::VectorXd weight(rows);
  for (int j = 0; j < kNumJoints; ++j) {
    double sq = 0.0, torque_sq = 0.0;
    for (int r = j; r < rows; r += kNumJoints) {
      sq += residual[r] * residual[r];
      torque_sq += data.torque_Nm[r] * data.torque_Nm[r];
    }
    const double floor = 1e-12 * std::sqrt(torque_sq / fit.samples) + 1e-300;
    fit.joint_noise_Nm[j] = std::max(std::sqrt(sq / per_joint_dof), floor);
    for (int r = j; r < rows; r += kNumJoints) weight[r] = 1.0 / fit.joint_noise_Nm[j];
  }
  const Eigen::MatrixXd weighted_y = weight.asDiagonal() * data.regressor;
  const Eigen::VectorXd weighted_tau = weight.asDiagonal() * data.torque_Nm;
  const ScaledSolve weighted(weighted_y, options, unexcited);
  fit.beta = weighted.solve(weighted_tau);
  fit.information = weighted.unscaledFactor();
  fit.residual_sq = (weighted_tau - weighted_y * fit.beta).squaredNorm();

  // The condition number of what the data showed; then the prior's values, where they showed nothing.
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Eigen::MatrixXd(fit.information));
  const Eigen::VectorXd singular = svd.singularValues();
  fit.condition_number = singular[0] / singular[kBaseParameters - 1 - static_cast<int>(fit.from_prior.size())];
  // U's rows are in the QR's pivot order, its last (zero) rows those of the zero columns: each one becomes a datum
  // that holds its parameter at the prior's value.
  const double firmest = fit.information.cwiseAbs().maxCoeff();
  int free_row = fit.rank;
  for (const int c : fit.from_prior) {
    fit.beta[c] = (*options.prior)[c];
    fit.information.row(free_row).setZero();
    fit.information.col(c).setZero();
    fit.information(free_row++, c) = firmest;
  }
  // sigma^2 (W'W)^-1, sigma^2 the weighted residual's variance (near 1 once weighted).
  const double sigma_sq = fit.residual_sq / (rows - kBaseParameters);
  const Square inverse_factor = fit.information.inverse();
  const Square covariance = sigma_sq * inverse_factor * inverse_factor.transpose();
  for (int c = 0; c < kBaseParameters; ++c) {
    if (std::find(fit.from_prior.begin(), fit.from_prior.end(), c) != fit.from_prior.end()) {
      fit.std_dev[c] = fit.relative_std[c] = std::numeric_limits<double>::quiet_NaN();  // not measured at all
      continue;
    }
    fit.std_dev[c] = std::sqrt(covariance(c, c));
    fit.relative_std[c] = fit.std_dev[c] / std::max(std::abs(fit.beta[c]), 1e-300);
    if (fit.relative_std[c] > options.poorly_determined_relative_std) fit.poorly_determined.push_back(c);
  }
  return fit;
}

}  // namespace arm
