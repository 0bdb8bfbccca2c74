#include "arm_identify/torque_validation.hpp"

#include <cmath>

namespace arm {

TorqueValidation validateTorque(const RigidBodyParams& params, const FilteredMotion& motion) {
  const RigidBodyDynamics dynamics(params);
  const auto n = static_cast<size_t>(motion.ticks());
  std::vector<JointVector> predicted(n);
  for (size_t k = 0; k < n; ++k) predicted[k] = dynamics.inverseDynamics(motion.q[k], motion.w[k], motion.a[k]);
  std::vector<double> series(n);
  for (int j = 0; j < kNumJoints; ++j) {
    for (size_t k = 0; k < n; ++k) series[k] = predicted[k][j];
    motion.filterLikeTheTorque(series);
    for (size_t k = 0; k < n; ++k) predicted[k][j] = series[k];
  }

  TorqueValidation v;
  JointVector error_sq = JointVector::Zero(), measured_sq = JointVector::Zero();
  for (int k = motion.first_tick; k < motion.end_tick; ++k) {
    const auto tick = static_cast<size_t>(k);
    v.t_s.push_back(motion.t_s[tick]);
    v.predicted_Nm.push_back(predicted[tick]);
    v.measured_Nm.push_back(motion.torque_Nm[tick]);
    error_sq += (predicted[tick] - motion.torque_Nm[tick]).cwiseAbs2();
    measured_sq += motion.torque_Nm[tick].cwiseAbs2();
  }
  if (v.samples() == 0) return v;
  const double count = v.samples();
  for (int j = 0; j < kNumJoints; ++j) {
    v.rms_Nm[j] = std::sqrt(error_sq[j] / count);
    const double measured_rms = std::sqrt(measured_sq[j] / count);
    v.nrms[j] = measured_rms > 0.0 ? v.rms_Nm[j] / measured_rms : 0.0;
  }
  return v;
}

TorqueValidation validateTorque(const RigidBodyParams& params, const Recording& recording,
                                const FilterOptions& options) {
  return validateTorque(params, filterMotion(recording, options));
}

}  // namespace arm
