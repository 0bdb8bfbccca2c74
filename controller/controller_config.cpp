#include "controller_config.hpp"

#include "arm_config/config_error.hpp"
#include "arm_config/table_reader.hpp"

#include <string>

namespace arm {
namespace {

// The lecture's cascade (law "lecture"): position loop, then velocity PI. Its limits bound computed torque too.
void readJointControl(TableReader& controller, JointControlConfig& out) {
  controller.joints("velocity_kp", out.velocity.kp, kNonNegative);
  controller.joints("velocity_ki", out.velocity.ki, kNonNegative);
  controller.joints(controller.renamed("torque_limit_Nm", "torque_max_Nm"), out.velocity.torque_max_Nm, kPositive);
  controller.joints("position_kp", out.position_kp, kNonNegative);
  controller.joints(controller.renamed("velocity_limit_rad_s", "velocity_max_rad_s"), out.velocity_max_rad_s,
                    kPositive);
}

void readComputedTorque(TableReader computed_torque, ComputedTorqueConfig& out) {
  computed_torque.joints("position_bandwidth_hz", out.position_bandwidth_hz, kPositive);
  computed_torque.joints("velocity_bandwidth_hz", out.velocity_bandwidth_hz, kPositive);
  computed_torque.joints("integral_bandwidth_hz", out.integral_bandwidth_hz, kPositive);
  computed_torque.flag("drive_impedance", out.drive_impedance);
  computed_torque.rejectUnknownKeys();
}

// A trapezoid's cruise speed and ramps along its path: not a joint limit (m/s and rad/s mixed on a pose line).
void readTrajectory(TableReader trajectory, ProfileLimits& out) {
  trajectory.number("max_velocity", out.max_velocity, kPositive);
  trajectory.number("acceleration", out.acceleration, kPositive);
  trajectory.number("deceleration", out.deceleration, kPositive);
  trajectory.rejectUnknownKeys();
}

void readReached(TableReader reached, ReachedTolerance& out) {
  reached.number("position_tolerance_m", out.position_m, kPositive);
  reached.number("angle_tolerance_rad", out.angle_rad, kPositive);
  reached.number("velocity_tolerance_rad_s", out.velocity_rad_s, kPositive);
  reached.rejectUnknownKeys();
}

// What trips each reflex (reflexes.hpp) and how the arm reacts (reflex_reaction.hpp). The supervisor's period,
// joint limits and worst-case delay are the controller's own, not read here.
void readReflexes(TableReader reflexes, ReflexSettings& out) {
  ReflexSupervisor::Config& s = out.supervision;
  reflexes.joints("following_error_rad", s.following_error_limit_rad, kPositive);
  reflexes.number("following_error_time_s", s.following_error_time_s, kNonNegative);
  reflexes.joints("joint_limit_margin_rad", s.joint_limit_margin_rad, kNonNegative);
  reflexes.number("torque_saturation_fraction", s.torque_saturation_fraction, kPositive);
  reflexes.number("torque_saturation_time_s", s.torque_saturation_time_s, kNonNegative);
  reflexes.number("oscillation_floor_rad_s", s.oscillation.floor_rad_s, kPositive);
  reflexes.integer("oscillation_half_cycles", s.oscillation.half_cycles, 2, OscillationDetector::kMaxHalfCycles);
  reflexes.number("oscillation_window_s", s.oscillation.window_s, kPositive);
  reflexes.number("oscillation_sustain_ratio", s.oscillation.sustain_ratio, kPositive);
  reflexes.integer("loop_delay_window_ticks", s.loop_delay.window_ticks, 1, LoopDelayMonitor::kMaxWindowTicks);
  reflexes.integer("loop_delay_late_states", s.loop_delay.late_or_lost_limit, 0, s.loop_delay.window_ticks - 1);
  reflexes.number("observer_gain_per_s", s.observer.gain_per_s, kPositive);
  reflexes.joints("contact_threshold_Nm", s.contact_threshold_Nm, kPositive);
  reflexes.joints("collision_threshold_Nm", s.collision_threshold_Nm, kPositive);
  reflexes.number("collision_precedence_s", s.collision_precedence_s, kNonNegative);
  ReactionConfig& r = out.reaction;
  reflexes.choice<CollisionReaction>("collision_reaction", r.collision,
                                     {{"float", CollisionReaction::Float}, {"retract", CollisionReaction::Retract}});
  reflexes.number("damping_per_s", r.damping_per_s, kPositive);
  reflexes.number("hold_frequency_rad_s", r.hold_frequency_rad_s, kPositive);
  reflexes.number("rest_velocity_rad_s", r.rest_velocity_rad_s, kPositive);
  reflexes.number("rest_time_s", r.rest_time_s, kPositive);
  reflexes.number("retract_m", r.retract_m, kPositive);
  reflexes.number("retract_time_s", r.retract_time_s, kPositive);
  reflexes.number("stop_timeout_s", r.stop_timeout_s, kPositive);
  reflexes.integer("fallback_delay_ticks", out.fallback_delay_ticks, 0, 50);
  reflexes.rejectUnknownKeys();
  if (s.torque_saturation_fraction > 1.0) {
    throw ConfigError("config key '" + reflexes.name("torque_saturation_fraction") + "': " +
                      std::to_string(s.torque_saturation_fraction) +
                      "; expected a fraction of the torque limit, > 0 and at most 1 (the torque never passes its limit)");
  }
  for (int i = 0; i < kNumJoints; ++i) {
    if (s.contact_threshold_Nm[i] <= s.collision_threshold_Nm[i]) continue;
    throw ConfigError("config key '" + reflexes.name("contact_threshold_Nm") + "': joint " + std::to_string(i + 1) +
                      "'s " + std::to_string(s.contact_threshold_Nm[i]) + " N m is above its collision threshold " +
                      std::to_string(s.collision_threshold_Nm[i]) + " N m (" + reflexes.name("collision_threshold_Nm") +
                      "): contact is flagged below a collision");
  }
}

}  // namespace

void readController(TableReader controller, ControllerConfig& out) {
  controller.choice<ControlLaw>("law", out.law,
                                {{"lecture", ControlLaw::Lecture}, {"computed_torque", ControlLaw::ComputedTorque}});
  controller.integer("worst_case_delay_ticks", out.worst_case_delay_ticks, 0, 50);
  controller.flag("allow_unstable", out.allow_unstable);
  readJointControl(controller, out.joint_control);
  readComputedTorque(controller.section("computed_torque"), out.computed_torque);
  controller.choice<ElbowChoice>("elbow", out.default_elbow,
                                 {{"up", ElbowChoice::Up}, {"down", ElbowChoice::Down},
                                  {"nearest", ElbowChoice::Nearest}});
  controller.number("status_rate_hz", out.status_rate_hz, kPositive);
  controller.number("rejected_display_s", out.rejected_display_s, kNonNegative);
  controller.integer("path_check_samples", out.path_check_samples, 2, 100000);
  controller.number("state_timeout_ms", out.state_timeout_ms, kPositive);
  readTrajectory(controller.section("pose_trajectory"), out.pose_trajectory);
  readTrajectory(controller.section("joint_trajectory"), out.joint_trajectory);
  readReached(controller.section("reached"), out.reached);
  readReflexes(controller.section("reflexes"), out.reflexes);
  controller.rejectUnknownKeys();
}

}  // namespace arm
