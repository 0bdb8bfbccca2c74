#include "arm_identify/regression_data.hpp"

#include <algorithm>

namespace arm {

RegressionData stackRegression(const FilteredMotion& motion, const DynamicsRegressor& regressor, int decimation) {
  const int n = motion.ticks();
  const int step = std::max(1, decimation);
  // The regressor's entries as series over every tick, so that each can be filtered as the torque was.
  constexpr int kEntries = kNumJoints * kBaseParameters;
  std::vector<std::vector<double>> series(kEntries, std::vector<double>(static_cast<size_t>(n)));
  for (int k = 0; k < n; ++k) {
    const auto tick = static_cast<size_t>(k);
    const BaseRegressor y = regressor.base(motion.q[tick], motion.w[tick], motion.a[tick]);
    for (int e = 0; e < kEntries; ++e) series[static_cast<size_t>(e)][tick] = y(e % kNumJoints, e / kNumJoints);
  }
  for (std::vector<double>& s : series) motion.filterLikeTheTorque(s);

  const int samples = (motion.end_tick - motion.first_tick + step - 1) / step;
  RegressionData data;
  data.regressor.resize(kNumJoints * samples, kBaseParameters);
  data.torque_Nm.resize(kNumJoints * samples);
  for (int s = 0; s < samples; ++s) {
    const auto tick = static_cast<size_t>(motion.first_tick + s * step);
    for (int j = 0; j < kNumJoints; ++j) {
      const int row = kNumJoints * s + j;
      for (int c = 0; c < kBaseParameters; ++c) {
        data.regressor(row, c) = series[static_cast<size_t>(c * kNumJoints + j)][tick];
      }
      data.torque_Nm[row] = motion.torque_Nm[tick][j];
    }
  }
  return data;
}

}  // namespace arm
