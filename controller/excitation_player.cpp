#include "excitation_player.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace arm {
namespace {

std::string joints(const char* fmt, const JointVector& v) {
  char text[160];
  std::snprintf(text, sizeof text, fmt, v[0], v[1], v[2]);
  return text;
}

int worstJoint(const JointVector& excess) {
  int worst = 0;
  excess.maxCoeff(&worst);
  return worst;
}

}  // namespace

JointVector peakModelTorque(const FourierTrajectory& t, const DynamicsConfig& dynamics, int samples) {
  // On the stack, not through makeDynamicsModel: taking a target in allocates only for a refusal's reason.
  const SeedModel seed(dynamics.seed);
  const RigidBodyModel rigid(dynamics.rigid_body, dynamics.period_s, dynamics.substeps);
  const DynamicsModel& model = dynamics.model == DynamicsModelKind::Seed ? static_cast<const DynamicsModel&>(seed)
                                                                         : static_cast<const DynamicsModel&>(rigid);
  JointVector peak = JointVector::Zero();
  const int n = std::max(samples, 2);
  for (int k = 0; k < n; ++k) {
    const FourierSample s = t.sample(t.period_s() * k / n);
    const JointVector& q = s.position_rad;
    const JointVector& w = s.velocity_rad_s;
    const JointVector torque = model.massMatrix(q) * s.acceleration_rad_s2 + model.motionBias(q, w) + model.friction(w);
    peak = peak.cwiseMax(torque.cwiseAbs());
  }
  return peak;
}

bool checkExcitation(const FourierTrajectory& t, const MotionControllerConfig& config, std::string& reason) {
  char text[256];
  if (!(t.startSpeed() <= kExcitationRestSpeed_rad_s) || !(t.startAcceleration() <= kExcitationRestAcceleration_rad_s2)) {
    std::snprintf(text, sizeof text,
                  "the excitation does not start at rest (speed %.3g rad/s, acceleration %.3g rad/s^2 at t = 0): "
                  "sum_l l a_il and sum_l l^2 b_il must be 0 for every joint",
                  t.startSpeed(), t.startAcceleration());
    reason = text;
    return false;
  }
  const FourierExtremes e = extremesOf(t, kControllerExcitationSamples);
  const JointLimits& limits = config.limits;
  const JointVector below = limits.min_rad - e.min_position_rad;
  const JointVector above = e.max_position_rad - limits.max_rad;
  if (below.maxCoeff() > 0.0 || above.maxCoeff() > 0.0) {
    const bool low = below.maxCoeff() >= above.maxCoeff();
    const int j = worstJoint(low ? below : above);
    std::snprintf(text, sizeof text, "the excitation leaves joint %d's limits: it reaches %.4f rad, the limit is %.4f",
                  j + 1, low ? e.min_position_rad[j] : e.max_position_rad[j], low ? limits.min_rad[j] : limits.max_rad[j]);
    reason = text;
    return false;
  }
  // The speed the position loop may ask for (w_max) and the arm's own limit, whichever is lower.
  const JointVector speed_limit = config.motion.joint_control.velocity_max_rad_s.cwiseMin(limits.velocity_max_rad_s);
  const JointVector too_fast = e.max_speed_rad_s - speed_limit;
  if (too_fast.maxCoeff() > 0.0) {
    const int j = worstJoint(too_fast);
    std::snprintf(text, sizeof text,
                  "the excitation is too fast: joint %d reaches %.4f rad/s, its velocity limit is %.4f "
                  "(controller.velocity_limit_rad_s, arm.joint_velocity_limit_rad_s)",
                  j + 1, e.max_speed_rad_s[j], speed_limit[j]);
    reason = text;
    return false;
  }
  // An excitation is as hard as its torque allows: what the controller's model needs along it, against T_max.
  const JointVector torque = peakModelTorque(t, config.dynamics, kControllerExcitationSamples);
  const JointVector& torque_limit = config.motion.joint_control.velocity.torque_max_Nm;
  const JointVector too_hard = torque - torque_limit;
  if (too_hard.maxCoeff() > 0.0) {
    const int j = worstJoint(too_hard);
    std::snprintf(text, sizeof text,
                  "the excitation needs too much torque: joint %d needs %.4f N m by the controller's model, its "
                  "limit is %.4f (controller.torque_limit_Nm)",
                  j + 1, torque[j], torque_limit[j]);
    reason = text;
    return false;
  }
  return true;
}

bool atExcitationStart(const FourierTrajectory& t, const JointVector& q, const JointVector& w, std::string& reason) {
  const double off = (q - t.q_start).cwiseAbs().maxCoeff();
  const double speed = w.cwiseAbs().maxCoeff();
  if (off <= kExcitationStartTolerance_rad && speed <= kExcitationStartSpeed_rad_s) return true;
  char text[96];
  if (off > kExcitationStartTolerance_rad) {
    std::snprintf(text, sizeof text, " (the arm is %.4f rad from it, more than %.3g)", off, kExcitationStartTolerance_rad);
  } else {
    std::snprintf(text, sizeof text, " (the arm moves at %.4f rad/s: it must be nearly at rest)", speed);
  }
  reason = joints("move to the excitation's start first: joint target %.6f %.6f %.6f rad", t.q_start) + text;
  return false;
}

double ExcitationPlayer::progress(double tau_s) const { return std::clamp(tau_s / duration_s(), 0.0, 1.0); }

double ExcitationPlayer::advance(TimeScaling& scaling, double dt_s, double tau_s, const ProfileLimits& limits) const {
  double speed = 0.0;
  double acceleration = 0.0;
  if (tau_s < duration_s()) {
    const FourierSample s = trajectory_.sample(tau_s);
    int fastest = 0;
    speed = s.velocity_rad_s.cwiseAbs().maxCoeff(&fastest);
    // d|q'_k|/dtau for the fastest joint k.
    acceleration = s.velocity_rad_s[fastest] >= 0.0 ? s.acceleration_rad_s2[fastest] : -s.acceleration_rad_s2[fastest];
  }
  return scaling.advance(dt_s, speed, acceleration, limits);
}

void ExcitationPlayer::reference(double tau_s, const TimeScaling& scaling, bool feed_forward, JointReference& ref) const {
  if (tau_s >= duration_s()) {
    ref = {trajectory_.q_start, JointVector::Zero(), JointVector::Zero()};
    return;
  }
  const FourierSample s = trajectory_.sample(tau_s);
  ref.position_rad = s.position_rad;
  if (!feed_forward) return;
  const double r = scaling.rate();
  ref.velocity_rad_s = s.velocity_rad_s * r;
  ref.acceleration_rad_s2 = s.acceleration_rad_s2 * (r * r) + s.velocity_rad_s * scaling.rateChange();
}

}  // namespace arm
