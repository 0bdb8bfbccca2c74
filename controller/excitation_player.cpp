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

bool checkExcitation(const FourierTrajectory& t, const MotionControllerConfig& config, std::string& reason) {
  char text[256];
  if (t.startSpeed() > kExcitationRestSpeed_rad_s || t.startAcceleration() > kExcitationRestAcceleration_rad_s2) {
    std::snprintf(text, sizeof text,
                  "the excitation does not start at rest (speed %.3g rad/s, acceleration %.3g rad/s^2 at t = 0): "
                  "sum_l l a_il and sum_l l^2 b_il must be 0 for every joint",
                  t.startSpeed(), t.startAcceleration());
    reason = text;
    return false;
  }
  const FourierExtremes e = extremesOf(t, kExcitationCheckSamples);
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
  const ProfileLimits& trajectory = config.motion.joint_trajectory;
  const JointVector too_fast = e.max_speed_rad_s.array() - trajectory.max_velocity;
  if (too_fast.maxCoeff() > 0.0) {
    const int j = worstJoint(too_fast);
    std::snprintf(text, sizeof text,
                  "the excitation is too fast: joint %d reaches %.4f rad/s, the joint trajectory's max_velocity is %.4f",
                  j + 1, e.max_speed_rad_s[j], trajectory.max_velocity);
    reason = text;
    return false;
  }
  const double acceleration = std::min(trajectory.acceleration, trajectory.deceleration);
  const JointVector too_hard = e.max_acceleration_rad_s2.array() - acceleration;
  if (too_hard.maxCoeff() > 0.0) {
    const int j = worstJoint(too_hard);
    std::snprintf(text, sizeof text,
                  "the excitation accelerates too hard: joint %d reaches %.4f rad/s^2, the joint trajectory allows %.4f",
                  j + 1, e.max_acceleration_rad_s2[j], acceleration);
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
    std::snprintf(text, sizeof text, " (the arm moves at %.4f rad/s: it must be at rest)", speed);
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
