#pragma once
// What the config tests share: the paths of the shipped files, every field of SystemConfig, to compare whole
// configs field by field and name what differs, and the error a text is refused with.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "arm_config/config.hpp"

// The shipped files, config/arm.toml and config/physical-arm.toml: the build gives their paths.
#ifndef ARM_DEFAULT_CONFIG
#error "ARM_DEFAULT_CONFIG must be the path of config/arm.toml"
#endif
#ifndef ARM_PHYSICAL_CONFIG
#error "ARM_PHYSICAL_CONFIG must be the path of config/physical-arm.toml"
#endif

namespace arm {

inline SystemConfig defaults() { return parseConfig("", "defaults"); }

// Every field of SystemConfig, once. A field added to the struct belongs here too, or the comparisons below
// cannot see it.
#define ARM_CONFIG_FIELDS(X) \
  X(lcm.url) \
  X(lcm.channel_prefix) \
  X(loop.rate_hz) \
  X(geometry.link_lengths_m) \
  X(geometry.tcp_offset_m) \
  X(limits.min_rad) \
  X(limits.max_rad) \
  X(limits.velocity_max_rad_s) \
  X(dynamics.model) \
  X(dynamics.seed.period_s) \
  X(dynamics.seed.link_lengths_m) \
  X(dynamics.seed.link2_mass_kg) \
  X(dynamics.seed.link3_mass_kg) \
  X(dynamics.seed.end_mass_kg) \
  X(dynamics.seed.damping) \
  X(dynamics.seed.gravity_m_s2) \
  X(dynamics.rigid_body.link_lengths_m) \
  X(dynamics.rigid_body.links[0].mass_kg) \
  X(dynamics.rigid_body.links[0].com_m) \
  X(dynamics.rigid_body.links[0].inertia_kg_m2) \
  X(dynamics.rigid_body.links[0].com_y_m) \
  X(dynamics.rigid_body.links[1].mass_kg) \
  X(dynamics.rigid_body.links[1].com_m) \
  X(dynamics.rigid_body.links[1].inertia_kg_m2) \
  X(dynamics.rigid_body.links[1].com_y_m) \
  X(dynamics.rigid_body.links[2].mass_kg) \
  X(dynamics.rigid_body.links[2].com_m) \
  X(dynamics.rigid_body.links[2].inertia_kg_m2) \
  X(dynamics.rigid_body.links[2].com_y_m) \
  X(dynamics.rigid_body.armature_kg_m2) \
  X(dynamics.rigid_body.viscous_Nm_s_rad) \
  X(dynamics.rigid_body.coulomb_Nm) \
  X(dynamics.rigid_body.coulomb_smoothing_rad_s) \
  X(dynamics.rigid_body.gravity_m_s2) \
  X(dynamics.integrator) \
  X(dynamics.substeps) \
  X(dynamics.period_s) \
  X(plant.deviations.payload_kg) \
  X(plant.deviations.actuation_delay_us) \
  X(plant.deviations.encoder_counts_per_turn) \
  X(plant.deviations.position_noise_rad) \
  X(plant.deviations.velocity_noise_rad_s) \
  X(plant.deviations.noise_seed) \
  X(plant.initial_position_rad) \
  X(plant.torque_limit_Nm) \
  X(plant.command_timeout_ms) \
  X(plant.lockstep_resend_ms) \
  X(plant.status_rate_hz) \
  X(plant.can.heartbeat_rate_hz) \
  X(plant.can.encoder_rate_hz) \
  X(plant.can.watchdog_timeout_ms) \
  X(plant.can.torques_msg_rate_ms) \
  X(controller.law) \
  X(controller.joint_control.position_kp) \
  X(controller.joint_control.velocity_max_rad_s) \
  X(controller.joint_control.velocity.kp) \
  X(controller.joint_control.velocity.ki) \
  X(controller.joint_control.velocity.torque_max_Nm) \
  X(controller.computed_torque.position_bandwidth_hz) \
  X(controller.computed_torque.velocity_bandwidth_hz) \
  X(controller.computed_torque.integral_bandwidth_hz) \
  X(controller.worst_case_delay_ticks) \
  X(controller.allow_unstable) \
  X(controller.pose_trajectory.max_velocity) \
  X(controller.pose_trajectory.acceleration) \
  X(controller.pose_trajectory.deceleration) \
  X(controller.joint_trajectory.max_velocity) \
  X(controller.joint_trajectory.acceleration) \
  X(controller.joint_trajectory.deceleration) \
  X(controller.default_elbow) \
  X(controller.reached.position_m) \
  X(controller.reached.angle_rad) \
  X(controller.reached.velocity_rad_s) \
  X(controller.status_rate_hz) \
  X(controller.rejected_display_s) \
  X(controller.path_check_samples) \
  X(controller.state_timeout_ms) \
  X(can.interface) \
  X(can.bitrate_bps) \
  X(can.protocol) \
  X(can.node_ids) \
  X(can.gear_ratios) \
  X(can.directions) \
  X(can.zero_offsets_turns) \
  X(can.torque_limits_Nm) \
  X(bridge.command_timeout_ms) \
  X(bridge.idle_timeout_ms) \
  X(bridge.encoder_timeout_ms) \
  X(bridge.heartbeat_timeout_ms) \
  X(bridge.startup_timeout_ms) \
  X(bridge.status_rate_hz) \
  X(safety.on_limit) \
  X(safety.conflict_window_ms) \
  X(realtime.mode) \
  X(realtime.priority) \
  X(realtime.cpu) \
  X(realtime.plant_cpu) \
  X(realtime.controller_cpu) \
  X(realtime.bridge_cpu)

// Names of the fields that differ between two configs.
inline std::set<std::string> differences(const SystemConfig& a, const SystemConfig& b) {
  std::set<std::string> out;
#define ARM_CMP(field) \
  if (!(a.field == b.field)) out.insert(#field);
  ARM_CONFIG_FIELDS(ARM_CMP)
#undef ARM_CMP
  return out;
}

inline std::set<std::string> allFields() {
  std::set<std::string> out;
#define ARM_NAME(field) out.insert(#field);
  ARM_CONFIG_FIELDS(ARM_NAME)
#undef ARM_NAME
  return out;
}

inline std::string joined(const std::set<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "<none>" : out;
}

// The ConfigError message for a text (and overrides); a failure if nothing or something else is thrown.
inline std::string configError(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    parseConfig(text, "test.toml", overrides);
  } catch (const ConfigError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw something other than ConfigError: " << e.what() << "\nfor: " << text;
    return {};
  }
  ADD_FAILURE() << "no ConfigError for:\n" << text;
  return {};
}

}  // namespace arm
