#include "arm_identify/excitation_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace arm {

namespace {
constexpr double kBisectionSteps = 14;  // the torque's share of its bound within 1e-4 of the largest that fits
}

const char* toString(AmplitudeBound bound) {
  switch (bound) {
    case AmplitudeBound::None: return "none";
    case AmplitudeBound::Position: return "position";
    case AmplitudeBound::Speed: return "speed";
    case AmplitudeBound::Acceleration: return "acceleration";
    case AmplitudeBound::Torque: return "torque";
  }
  return "unknown";
}

ExcitationFit::ExcitationFit(const ExcitationLimits& limits, const ExcitationMargins& margins, double amplitude_scale,
                             int samples)
    : limits_(limits),
      margins_(margins),
      model_(limits.model),
      amplitude_scale_(amplitude_scale),
      samples_(std::max(samples, 2)),
      low_(limits.joint_min_rad.array() + margins.position_margin_rad),
      high_(limits.joint_max_rad.array() - margins.position_margin_rad),
      speed_bound_(margins.speed_share * limits.velocity_limit_rad_s),
      torque_bound_(margins.torque_share * limits.torque_limit_Nm),
      shape_(static_cast<size_t>(samples_)) {}

double ExcitationFit::torqueRatio(const FourierTrajectory& trajectory, const JointVector& scale) const {
  double worst = 0.0;
  for (const FourierSample& s : shape_) {
    const JointVector q = trajectory.q_start + scale.cwiseProduct(s.position_rad - trajectory.q_start);
    const JointVector tau =
        model_.inverseDynamics(q, scale.cwiseProduct(s.velocity_rad_s), scale.cwiseProduct(s.acceleration_rad_s2));
    worst = std::max(worst, tau.cwiseAbs().cwiseQuotient(torque_bound_).maxCoeff());
  }
  return worst;
}

ExcitationVerdict ExcitationFit::fit(FourierTrajectory& trajectory, AmplitudeBounds* bound_by) const {
  AmplitudeBounds bounds{};
  const JointVector& q0 = trajectory.q_start;
  for (int i = 0; i < kNumJoints; ++i) {
    if (q0[i] < low_[i]) return {ExcitationFault::BelowJointMin, i, q0[i], low_[i], limits_.joint_min_rad[i], "", ""};
    if (q0[i] > high_[i]) return {ExcitationFault::AboveJointMax, i, q0[i], high_[i], limits_.joint_max_rad[i], "", ""};
  }
  const JointVector hold_Nm = model_.inverseDynamics(q0, JointVector::Zero(), JointVector::Zero()).cwiseAbs();
  for (int i = 0; i < kNumJoints; ++i) {
    if (hold_Nm[i] > torque_bound_[i]) {
      return {ExcitationFault::HoldTorqueTooHigh, i, hold_Nm[i], torque_bound_[i], limits_.torque_limit_Nm[i], "", ""};
    }
  }

  JointVector rise = JointVector::Zero(), fall = JointVector::Zero(), speed = JointVector::Zero(),
              acceleration = JointVector::Zero();
  for (int k = 0; k < samples_; ++k) {
    FourierSample& s = shape_[static_cast<size_t>(k)];
    s = trajectory.sample(trajectory.period_s() * k / samples_);
    rise = rise.cwiseMax(s.position_rad - q0);
    fall = fall.cwiseMax(q0 - s.position_rad);
    speed = speed.cwiseMax(s.velocity_rad_s.cwiseAbs());
    acceleration = acceleration.cwiseMax(s.acceleration_rad_s2.cwiseAbs());
  }
  JointVector scale = JointVector::Zero();
  for (int i = 0; i < kNumJoints; ++i) {
    double most = std::numeric_limits<double>::infinity();
    const auto consider = [&](double room, double reach, AmplitudeBound bound) {
      if (reach > 0.0 && room / reach < most) {
        most = room / reach;
        bounds[static_cast<size_t>(i)] = bound;
      }
    };
    consider(high_[i] - q0[i], rise[i], AmplitudeBound::Position);
    consider(q0[i] - low_[i], fall[i], AmplitudeBound::Position);
    consider(speed_bound_[i], speed[i], AmplitudeBound::Speed);
    consider(margins_.acceleration_limit_rad_s2, acceleration[i], AmplitudeBound::Acceleration);
    scale[i] = std::isfinite(most) ? kSlack * amplitude_scale_ * most : 0.0;  // a joint that does not move stays
  }

  if (torqueRatio(trajectory, scale) > kSlack) {
    double fits = 0.0, fails = 1.0;  // shares of `scale`; at 0 the arm is held, which fits
    for (int step = 0; step < kBisectionSteps; ++step) {
      const double mid = 0.5 * (fits + fails);
      (torqueRatio(trajectory, mid * scale) > kSlack ? fails : fits) = mid;
    }
    scale *= fits;
    for (AmplitudeBound& b : bounds) b = AmplitudeBound::Torque;
  }
  for (int i = 0; i < kNumJoints; ++i) {
    for (int l = 0; l < trajectory.harmonics; ++l) {
      trajectory.a[static_cast<size_t>(i)][static_cast<size_t>(l)] *= scale[i];
      trajectory.b[static_cast<size_t>(i)][static_cast<size_t>(l)] *= scale[i];
    }
  }
  if (bound_by != nullptr) *bound_by = bounds;
  return {};
}

}  // namespace arm
