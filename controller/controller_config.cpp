#include "controller_config.hpp"

#include "arm_config/table_reader.hpp"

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
  controller.rejectUnknownKeys();
}

}  // namespace arm
