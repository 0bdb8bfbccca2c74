#pragma once
// The base parameters by weighted least squares (Gautier; Swevers et al.): an ordinary fit first, whose residual
// per joint gives that joint's noise, then every joint's rows weighted by 1 / its noise, so that joint 3's small
// torques count as much as joint 1's large ones. The friction columns are in the same fit, not in a second step:
// the inertial and the friction columns are not orthogonal over a recording (Coulomb's sign(q') correlates with
// gravity and with q'' on any finite run), so fitting one set with the other left out biases it, and one solve
// of 17 columns costs nothing more.
#include <optional>
#include <string>
#include <vector>

#include "arm_identify/regression_data.hpp"

namespace arm {

struct BaseFitOptions {
  // A column whose RMS is below this (in its own unit: rad/s^2, m/s^2, rad/s or 1) is not excited at all.
  double unexcited_column_rms = 1e-9;
  // With every column scaled to unit norm, the QR's pivots below this times the largest mean a rank deficiency:
  // the column depends on the others (an arm at rest: the gravity columns are constant, so alike).
  double rank_tolerance = 1e-8;
  // Estimated, but no better than this relative standard deviation: reported, not an error.
  double poorly_determined_relative_std = 0.1;
  // The base parameters of the arm the user starts from, and those that no motion of this arm can show
  // (unexcitedBaseParameters: link 1's moments without gravity). Those keep the prior's value, pinned in the
  // information as firmly as the best-seen parameter, instead of making the fit singular. Any other parameter the
  // recording does not show (a joint that does not move) is still an error.
  std::optional<BaseParameters> prior;
  std::vector<int> unseen_by_any_motion;
};

enum class BaseFitError { None, TooFewSamples, Singular };

struct BaseFit {
  BaseFitError error = BaseFitError::None;
  std::string reason;                 // in words, when not ok: what the data do not excite
  std::vector<int> not_excited;       // base indices (BaseParameter) that the data cannot tell
  std::vector<int> from_prior;        // of those, the ones kept at the prior's value (options.prior): std_dev NaN
  std::vector<int> poorly_determined; // estimated, with a relative standard deviation beyond the option's
  int rank = 0;
  int samples = 0;
  double condition_number = 0.0;      // of the weighted stacked regressor, columns in their own units
  BaseParameters beta = BaseParameters::Zero();
  BaseParameters std_dev = BaseParameters::Zero();       // from sigma^2 (W'W)^-1
  BaseParameters relative_std = BaseParameters::Zero();  // std_dev / |beta|
  JointVector joint_noise_Nm = JointVector::Zero();      // the ordinary fit's residual RMS per joint: 1 / weight
  // The weighted data term, ||W (Y beta' - tau)||^2 = ||information (beta' - beta)||^2 + residual_sq: what the
  // consistent fit minimises, with no need to keep the stacked rows.
  Eigen::Matrix<double, kBaseParameters, kBaseParameters> information =
      Eigen::Matrix<double, kBaseParameters, kBaseParameters>::Zero();
  double residual_sq = 0.0;

  bool ok() const { return error == BaseFitError::None; }
};

BaseFit fitBaseParameters(const RegressionData& data, const BaseFitOptions& options = {});

}  // namespace arm
