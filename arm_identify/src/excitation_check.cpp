#include "arm_identify/excitation_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace arm {

namespace {

ExcitationVerdict exceeded(ExcitationFault fault, int joint, double value, double bound, double limit) {
  return {fault, joint, value, bound, limit, "", ""};
}

bool coefficientsFinite(const FourierTrajectory& t) {
  for (int i = 0; i < kNumJoints; ++i) {
    for (int l = 0; l < kMaxFourierHarmonics; ++l) {
      if (!std::isfinite(t.a[static_cast<size_t>(i)][static_cast<size_t>(l)]) ||
          !std::isfinite(t.b[static_cast<size_t>(i)][static_cast<size_t>(l)])) {
        return false;
      }
    }
  }
  return t.q_start.allFinite();
}

// The first joint whose value passes its bound, by `exceeds(value, bound)`.
template <typename Exceeds>
ExcitationVerdict firstPast(ExcitationFault fault, const JointVector& value, const JointVector& bound,
                            const JointVector& limit, Exceeds exceeds) {
  for (int i = 0; i < kNumJoints; ++i) {
    if (exceeds(value[i], bound[i])) return exceeded(fault, i, value[i], bound[i], limit[i]);
  }
  return {};
}

}  // namespace

ExcitationVerdict checkTrajectoryFields(const FourierTrajectory& t) {
  if (!(t.base_frequency_hz > 0.0 && t.base_frequency_hz <= kMaxExcitationBaseFrequency_hz)) {
    return ExcitationVerdict::badOption("base_frequency_hz", t.base_frequency_hz, "above 0 and at most 1 Hz");
  }
  if (t.harmonics < 1 || t.harmonics > kMaxFourierHarmonics)
    return ExcitationVerdict::badOption("harmonics", t.harmonics, "1 to 8");
  if (t.periods < 1) return ExcitationVerdict::badOption("periods", t.periods, "at least 1");
  if (!(t.duration_s() <= kMaxExcitationDuration_s)) {
    return ExcitationVerdict::badOption("periods / base_frequency_hz", t.duration_s(), "at most 600 s");
  }
  if (!coefficientsFinite(t)) return ExcitationVerdict::badOption("coefficients", NAN, "finite");
  return {};
}

ExcitationVerdict checkMargins(const ExcitationLimits& limits, const ExcitationMargins& m) {
  if (!(m.position_margin_rad >= 0.0))
    return ExcitationVerdict::badOption("position_margin_rad", m.position_margin_rad, "0 rad or more");
  if (!(m.speed_share > 0.0 && m.speed_share <= 1.0))
    return ExcitationVerdict::badOption("speed_share", m.speed_share, "in (0, 1]");
  if (!(m.acceleration_limit_rad_s2 > 0.0)) {
    return ExcitationVerdict::badOption("acceleration_limit_rad_s2", m.acceleration_limit_rad_s2, "above 0 rad/s^2");
  }
  if (!(m.torque_share > 0.0 && m.torque_share <= 1.0))
    return ExcitationVerdict::badOption("torque_share", m.torque_share, "in (0, 1]");
  for (int i = 0; i < kNumJoints; ++i) {
    const double range = limits.joint_max_rad[i] - limits.joint_min_rad[i];
    if (!(range > 2.0 * m.position_margin_rad)) {
      return exceeded(ExcitationFault::JointRangeTooNarrow, i, range, 2.0 * m.position_margin_rad, range);
    }
  }
  return {};
}

ExcitationCheck checkExcitation(const FourierTrajectory& trajectory, const ExcitationLimits& limits,
                                const ExcitationMargins& margins, int samples) {
  ExcitationCheck check;
  check.verdict = checkMargins(limits, margins);
  if (check.verdict.ok()) check.verdict = checkTrajectoryFields(trajectory);
  if (!check.verdict.ok()) return check;

  const double start_speed = trajectory.startSpeed(), start_acceleration = trajectory.startAcceleration();
  if (start_speed > kExcitationRestTolerance || start_acceleration > kExcitationRestTolerance) {
    check.verdict = exceeded(ExcitationFault::NotAtRest, -1, std::max(start_speed, start_acceleration),
                             kExcitationRestTolerance, 0.0);
    return check;
  }

  const RigidBodyDynamics model(limits.model);
  const JointVector torque_bound = margins.torque_share * limits.torque_limit_Nm;
  const JointVector hold_Nm = model.inverseDynamics(trajectory.q_start, JointVector::Zero(), JointVector::Zero());
  check.verdict = firstPast(ExcitationFault::HoldTorqueTooHigh, hold_Nm.cwiseAbs(), torque_bound,
                            limits.torque_limit_Nm, [](double v, double b) { return v > b; });
  if (!check.verdict.ok()) return check;

  check.extremes = extremesOf(trajectory, samples);
  const int n = std::max(samples, 2);
  for (int k = 0; k < n; ++k) {
    const FourierSample s = trajectory.sample(trajectory.period_s() * k / n);
    const JointVector tau = model.inverseDynamics(s.position_rad, s.velocity_rad_s, s.acceleration_rad_s2);
    check.peak_torque_Nm = check.peak_torque_Nm.cwiseMax(tau.cwiseAbs());
  }

  const JointVector low = limits.joint_min_rad.array() + margins.position_margin_rad;
  const JointVector high = limits.joint_max_rad.array() - margins.position_margin_rad;
  const JointVector speed_bound = margins.speed_share * limits.velocity_limit_rad_s;
  const JointVector acceleration_limit = JointVector::Constant(margins.acceleration_limit_rad_s2);
  const auto above = [](double v, double b) { return v > b; };
  const ExcitationVerdict verdicts[] = {
      firstPast(ExcitationFault::BelowJointMin, check.extremes.min_position_rad, low, limits.joint_min_rad,
                [](double v, double b) { return v < b; }),
      firstPast(ExcitationFault::AboveJointMax, check.extremes.max_position_rad, high, limits.joint_max_rad, above),
      firstPast(ExcitationFault::TooFast, check.extremes.max_speed_rad_s, speed_bound, limits.velocity_limit_rad_s,
                above),
      firstPast(ExcitationFault::TooMuchAcceleration, check.extremes.max_acceleration_rad_s2, acceleration_limit,
                acceleration_limit, above),
      firstPast(ExcitationFault::TooMuchTorque, check.peak_torque_Nm, torque_bound, limits.torque_limit_Nm, above)};
  for (const ExcitationVerdict& v : verdicts) {
    if (!v.ok()) {
      check.verdict = v;
      break;
    }
  }
  return check;
}

const char* toString(ExcitationFault fault) {
  switch (fault) {
    case ExcitationFault::None: return "none";
    case ExcitationFault::BadOption: return "bad_option";
    case ExcitationFault::NotAtRest: return "not_at_rest";
    case ExcitationFault::JointRangeTooNarrow: return "joint_range_too_narrow";
    case ExcitationFault::BelowJointMin: return "below_joint_min";
    case ExcitationFault::AboveJointMax: return "above_joint_max";
    case ExcitationFault::TooFast: return "too_fast";
    case ExcitationFault::TooMuchAcceleration: return "too_much_acceleration";
    case ExcitationFault::TooMuchTorque: return "too_much_torque";
    case ExcitationFault::HoldTorqueTooHigh: return "hold_torque_too_high";
    case ExcitationFault::PoorlyConditioned: return "poorly_conditioned";
  }
  return "unknown";
}

std::string describe(const ExcitationVerdict& v) {
  char text[400];
  const int j = v.joint + 1;
  const double percent = v.limit != 0.0 ? 100.0 * v.bound / v.limit : 0.0;
  switch (v.fault) {
    case ExcitationFault::None: return "";
    case ExcitationFault::BadOption:
      std::snprintf(text, sizeof text, "%s is %g: expected %s", v.option, v.value, v.expected);
      break;
    case ExcitationFault::NotAtRest:
      std::snprintf(text, sizeof text, "the trajectory does not start at rest: %.3g rad/s or rad/s^2 at t = 0",
                    v.value);
      break;
    case ExcitationFault::JointRangeTooNarrow:
      std::snprintf(text, sizeof text,
                    "joint %d's range (arm.joint_min_rad to arm.joint_max_rad) is %.3f rad, no wider than its "
                    "margins at both ends (%.3f rad): it has no room to move",
                    j, v.value, v.bound);
      break;
    case ExcitationFault::BelowJointMin:
    case ExcitationFault::AboveJointMax:
      std::snprintf(text, sizeof text, "joint %d reaches %.3f rad, past %s %s its margin (%.3f rad)", j, v.value,
                    v.fault == ExcitationFault::BelowJointMin ? "arm.joint_min_rad" : "arm.joint_max_rad",
                    v.fault == ExcitationFault::BelowJointMin ? "plus" : "minus", v.bound);
      break;
    case ExcitationFault::TooFast:
      std::snprintf(text, sizeof text,
                    "joint %d reaches %.3f rad/s, above %.0f %% of its velocity limit (%.3f of %.3f rad/s, the "
                    "least of controller.velocity_limit_rad_s and arm.joint_velocity_limit_rad_s)",
                    j, v.value, percent, v.bound, v.limit);
      break;
    case ExcitationFault::TooMuchAcceleration:
      std::snprintf(text, sizeof text,
                    "joint %d reaches %.3f rad/s^2, above the acceleration limit acceleration_limit_rad_s2 (%.3f)", j,
                    v.value, v.bound);
      break;
    case ExcitationFault::TooMuchTorque:
    case ExcitationFault::HoldTorqueTooHigh:
      std::snprintf(
          text, sizeof text,
          "joint %d needs %.3f N m by the model %s, above %.0f %% of controller.torque_limit_Nm (%.3f of "
          "%.3f N m), which leaves room for an arm twice as heavy as its model",
          j, v.value,
          v.fault == ExcitationFault::HoldTorqueTooHigh ? "only to hold the arm at the start pose" : "on the way",
          percent, v.bound, v.limit);
      break;
    case ExcitationFault::PoorlyConditioned:
      std::snprintf(text, sizeof text,
                    "the best trajectory within the limits has a condition number of %.4g, above "
                    "max_condition_number (%.4g): the limits leave too little motion to tell the parameters apart",
                    v.value, v.bound);
      break;
  }
  return text;
}

}  // namespace arm
