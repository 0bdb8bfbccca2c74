// arm_config: one TOML text that sets every key, each landing in its own field.
#include "arm_config/config.hpp"

#include <gtest/gtest.h>

#include <array>
#include <set>
#include <string>

#include "config_test_support.hpp"

namespace arm {
namespace {

TEST(ConfigText, EveryKeyOverridesItsDefault) {
  const std::string text = R"(
[lcm]
url = "memq://"
channel_prefix = "ARM2_"
[loop]
rate_hz = 500.0
[arm]
link_lengths_m = [0.3, 0.25, 0.05]
tcp_offset_m = 0.04
joint_min_rad = [-1.0, -2.0, -3.0]
joint_max_rad = [1.5, 2.5, 3.0]
joint_velocity_limit_rad_s = [3.0, 3.5, 5.0]
[dynamics]
model = "rigid_body"
gravity_m_s2 = 1.62
[dynamics.seed]
link2_mass_kg = 0.7
link3_mass_kg = 0.6
end_mass_kg = 0.4
damping = 0.3
[dynamics.rigid_body]
link_mass_kg = [1.5, 1.25, 0.25]
link_com_m = [[0.15, 0.01], [0.125, -0.02], 0.05]
link_inertia_kg_m2 = [0.01, 0.005, 0.0001]
armature_kg_m2 = [0.002, 0.001, 0.0005]
viscous_friction_Nm_s_rad = [0.1, 0.05, 0.01]
coulomb_friction_Nm = [0.2, 0.1, 0.02]
coulomb_smoothing_rad_s = 0.05
integrator = "rk4"
substeps = 10
[plant]
initial_position_rad = [0.1, -0.2, 0.3]
torque_limit_Nm = [15.0, 12.0, 3.0]
command_timeout_ms = 75.0
lockstep_resend_ms = 5.0
status_rate_hz = 12.5
payload_kg = 0.2
actuation_delay_us = 2500.0
encoder_counts_per_turn = 16384
position_noise_rad = 1e-4
velocity_noise_rad_s = 2e-3
noise_seed = 42
[plant.can]
heartbeat_rate_hz = 5.0
encoder_rate_hz = 500.0
watchdog_timeout_ms = 200.0
torques_msg_rate_ms = 20
vel_limit_share = 2.0
vel_limit_tolerance = 1.5
[plant.obstacle]
enabled = true
point_m = [0.25, -0.1]
normal = [0.0, 2.0]
stiffness_N_m = 8000.0
damping_N_s_m = 35.0
[controller]
law = "computed_torque"
worst_case_delay_ticks = 3
allow_unstable = true
velocity_kp = [1.0, 2.0, 3.0]
velocity_ki = [4.0, 5.0, 6.0]
torque_limit_Nm = [7.0, 8.0, 9.0]
position_kp = [10.0, 11.0, 12.0]
velocity_limit_rad_s = [1.5, 2.5, 3.5]
elbow = "nearest"
status_rate_hz = 30.0
rejected_display_s = 0.0
path_check_samples = 50
state_timeout_ms = 80.0
[controller.computed_torque]
position_bandwidth_hz = [3.0, 3.5, 5.0]
velocity_bandwidth_hz = [15.0, 17.5, 25.0]
integral_bandwidth_hz = [1.0, 1.5, 2.5]
[controller.pose_trajectory]
max_velocity = 0.3
acceleration = 0.2
deceleration = 0.1
[controller.joint_trajectory]
max_velocity = 2.0
acceleration = 1.5
deceleration = 1.25
[controller.reached]
position_tolerance_m = 0.005
angle_tolerance_rad = 0.01
velocity_tolerance_rad_s = 0.05
[controller.reflexes]
following_error_rad = [0.3, 0.25, 0.4]
following_error_time_s = 0.2
joint_limit_margin_rad = [0.1, 0.2, 0.3]
torque_saturation_fraction = 0.95
torque_saturation_time_s = 0.25
oscillation_floor_rad_s = 0.7
oscillation_half_cycles = 8
oscillation_window_s = 1.5
oscillation_sustain_ratio = 0.7
loop_delay_window_ticks = 300
loop_delay_late_states = 120
observer_gain_per_s = 80.0
contact_threshold_Nm = [1.0, 0.5, 0.05]
collision_threshold_Nm = [3.0, 1.5, 0.2]
collision_precedence_s = 0.03
collision_reaction = "retract"
damping_per_s = 30.0
hold_frequency_rad_s = 15.0
rest_velocity_rad_s = 0.02
rest_time_s = 0.1
retract_m = 0.01
retract_time_s = 0.3
stop_timeout_s = 3.0
fallback_delay_ticks = 12
[can]
interface = "can1"
bitrate_bps = 500000.0
protocol = "odrive"
node_ids = [7, 8, 9]
gear_ratios = [9.0, 6.0, 1.0]
directions = [-1, 1, -1]
zero_offsets_turns = [0.25, -0.5, 0.125]
torque_limit_Nm = [10.0, 11.0, 2.0]
[bridge]
command_timeout_ms = 40.0
idle_timeout_ms = 300.0
encoder_timeout_ms = 60.0
heartbeat_timeout_ms = 700.0
startup_timeout_ms = 3000.0
status_rate_hz = 5.0
[safety]
on_limit = "refuse"
conflict_window_ms = 150.0
[realtime]
mode = "auto"
priority = 40
cpu = 1
plant_cpu = 0
controller_cpu = 1
bridge_cpu = 0
)";
  const SystemConfig c = parseConfig(text, "full.toml");
  EXPECT_EQ(c.lcm.url, "memq://");
  EXPECT_EQ(c.lcm.channel_prefix, "ARM2_");
  EXPECT_EQ(c.loop.rate_hz, 500.0);
  EXPECT_EQ(c.geometry.link_lengths_m, (std::array<double, 3>{0.3, 0.25, 0.05}));
  EXPECT_EQ(c.geometry.tcp_offset_m, 0.04);
  EXPECT_EQ(c.limits.min_rad, JointVector(-1.0, -2.0, -3.0));
  EXPECT_EQ(c.limits.max_rad, JointVector(1.5, 2.5, 3.0));
  EXPECT_EQ(c.limits.velocity_max_rad_s, JointVector(3.0, 3.5, 5.0));

  const DynamicsConfig& d = c.dynamics;
  EXPECT_EQ(d.model, DynamicsModelKind::RigidBody);
  EXPECT_EQ(d.seed.link2_mass_kg, 0.7);
  EXPECT_EQ(d.seed.link3_mass_kg, 0.6);
  EXPECT_EQ(d.seed.end_mass_kg, 0.4);
  EXPECT_EQ(d.seed.damping, 0.3);
  // One gravity for both models; the models' period and lengths come from [loop] and [arm].
  EXPECT_EQ(d.seed.gravity_m_s2, 1.62);
  EXPECT_EQ(d.rigid_body.gravity_m_s2, 1.62);
  EXPECT_DOUBLE_EQ(d.period_s, 0.002);
  EXPECT_DOUBLE_EQ(d.seed.period_s, 0.002);
  EXPECT_EQ(d.seed.link_lengths_m, (std::array<double, 3>{0.3, 0.25, 0.05}));
  EXPECT_EQ(d.rigid_body.link_lengths_m, (std::array<double, 3>{0.3, 0.25, 0.05}));
  const std::array<double, 3> mass{1.5, 1.25, 0.25}, com{0.15, 0.125, 0.05}, inertia{0.01, 0.005, 0.0001};
  const std::array<double, 3> com_y{0.01, -0.02, 0.0};  // the last link's is a number: on its axis
  for (size_t i = 0; i < 3; ++i) {
    SCOPED_TRACE("link " + std::to_string(i + 1));
    EXPECT_EQ(d.rigid_body.links[i].mass_kg, mass[i]);
    EXPECT_EQ(d.rigid_body.links[i].com_m, com[i]);
    EXPECT_EQ(d.rigid_body.links[i].com_y_m, com_y[i]);
    EXPECT_EQ(d.rigid_body.links[i].inertia_kg_m2, inertia[i]);
  }
  EXPECT_EQ(d.rigid_body.armature_kg_m2, JointVector(0.002, 0.001, 0.0005));
  EXPECT_EQ(d.rigid_body.viscous_Nm_s_rad, JointVector(0.1, 0.05, 0.01));
  EXPECT_EQ(d.rigid_body.coulomb_Nm, JointVector(0.2, 0.1, 0.02));
  EXPECT_EQ(d.rigid_body.coulomb_smoothing_rad_s, 0.05);
  EXPECT_EQ(d.integrator, RigidBodyIntegrator::RungeKutta4);
  EXPECT_EQ(d.substeps, 10);

  EXPECT_EQ(c.plant.initial_position_rad, JointVector(0.1, -0.2, 0.3));
  EXPECT_EQ(c.plant.torque_limit_Nm, JointVector(15.0, 12.0, 3.0));
  EXPECT_EQ(c.plant.command_timeout_ms, 75.0);
  EXPECT_EQ(c.plant.lockstep_resend_ms, 5.0);
  EXPECT_EQ(c.plant.status_rate_hz, 12.5);
  EXPECT_EQ(c.plant.deviations.payload_kg, 0.2);
  EXPECT_EQ(c.plant.deviations.actuation_delay_us, 2500.0);
  EXPECT_EQ(c.plant.deviations.encoder_counts_per_turn, 16384);
  EXPECT_EQ(c.plant.deviations.position_noise_rad, 1e-4);
  EXPECT_EQ(c.plant.deviations.velocity_noise_rad_s, 2e-3);
  EXPECT_EQ(c.plant.deviations.noise_seed, 42);
  EXPECT_EQ(c.plant.can.heartbeat_rate_hz, 5.0);
  EXPECT_EQ(c.plant.can.encoder_rate_hz, 500.0);
  EXPECT_EQ(c.plant.can.watchdog_timeout_ms, 200.0);
  EXPECT_EQ(c.plant.can.torques_msg_rate_ms, 20);
  EXPECT_EQ(c.plant.can.vel_limit_share, 2.0);
  EXPECT_EQ(c.plant.can.vel_limit_tolerance, 1.5);

  EXPECT_EQ(c.controller.law, ControlLaw::ComputedTorque);
  EXPECT_EQ(c.controller.worst_case_delay_ticks, 3);
  EXPECT_TRUE(c.controller.allow_unstable);
  const JointControlConfig& jc = c.controller.joint_control;
  EXPECT_EQ(jc.velocity.kp, JointVector(1.0, 2.0, 3.0));
  EXPECT_EQ(jc.velocity.ki, JointVector(4.0, 5.0, 6.0));
  EXPECT_EQ(jc.velocity.torque_max_Nm, JointVector(7.0, 8.0, 9.0));
  EXPECT_EQ(jc.position_kp, JointVector(10.0, 11.0, 12.0));
  EXPECT_EQ(jc.velocity_max_rad_s, JointVector(1.5, 2.5, 3.5));
  const ComputedTorqueConfig& ct = c.controller.computed_torque;
  EXPECT_EQ(ct.position_bandwidth_hz, JointVector(3.0, 3.5, 5.0));
  EXPECT_EQ(ct.velocity_bandwidth_hz, JointVector(15.0, 17.5, 25.0));
  EXPECT_EQ(ct.integral_bandwidth_hz, JointVector(1.0, 1.5, 2.5));
  EXPECT_EQ(c.controller.default_elbow, ElbowChoice::Nearest);
  EXPECT_EQ(c.controller.status_rate_hz, 30.0);
  EXPECT_EQ(c.controller.rejected_display_s, 0.0);
  EXPECT_EQ(c.controller.path_check_samples, 50);
  EXPECT_EQ(c.controller.state_timeout_ms, 80.0);
  EXPECT_EQ(c.controller.pose_trajectory.max_velocity, 0.3);
  EXPECT_EQ(c.controller.pose_trajectory.acceleration, 0.2);
  EXPECT_EQ(c.controller.pose_trajectory.deceleration, 0.1);
  EXPECT_EQ(c.controller.joint_trajectory.max_velocity, 2.0);
  EXPECT_EQ(c.controller.joint_trajectory.acceleration, 1.5);
  EXPECT_EQ(c.controller.joint_trajectory.deceleration, 1.25);
  EXPECT_EQ(c.controller.reached.position_m, 0.005);
  EXPECT_EQ(c.controller.reached.angle_rad, 0.01);
  EXPECT_EQ(c.controller.reached.velocity_rad_s, 0.05);
  const ReflexSettings& r = c.controller.reflexes;
  EXPECT_EQ(r.supervision.following_error_limit_rad, JointVector(0.3, 0.25, 0.4));
  EXPECT_EQ(r.supervision.following_error_time_s, 0.2);
  EXPECT_EQ(r.supervision.joint_limit_margin_rad, JointVector(0.1, 0.2, 0.3));
  EXPECT_EQ(r.supervision.torque_saturation_fraction, 0.95);
  EXPECT_EQ(r.supervision.torque_saturation_time_s, 0.25);
  EXPECT_EQ(r.supervision.oscillation.floor_rad_s, 0.7);
  EXPECT_EQ(r.supervision.oscillation.half_cycles, 8);
  EXPECT_EQ(r.supervision.oscillation.window_s, 1.5);
  EXPECT_EQ(r.supervision.oscillation.sustain_ratio, 0.7);
  EXPECT_EQ(r.supervision.loop_delay.window_ticks, 300);
  EXPECT_EQ(r.supervision.loop_delay.late_or_lost_limit, 120);
  EXPECT_EQ(r.supervision.observer.gain_per_s, 80.0);
  EXPECT_EQ(r.supervision.contact_threshold_Nm, JointVector(1.0, 0.5, 0.05));
  EXPECT_EQ(r.supervision.collision_threshold_Nm, JointVector(3.0, 1.5, 0.2));
  EXPECT_EQ(r.supervision.collision_precedence_s, 0.03);
  EXPECT_EQ(r.reaction.collision, CollisionReaction::Retract);
  EXPECT_EQ(r.reaction.damping_per_s, 30.0);
  EXPECT_EQ(r.reaction.hold_frequency_rad_s, 15.0);
  EXPECT_EQ(r.reaction.rest_velocity_rad_s, 0.02);
  EXPECT_EQ(r.reaction.rest_time_s, 0.1);
  EXPECT_EQ(r.reaction.retract_m, 0.01);
  EXPECT_EQ(r.reaction.retract_time_s, 0.3);
  EXPECT_EQ(r.reaction.stop_timeout_s, 3.0);
  EXPECT_EQ(r.fallback_delay_ticks, 12);
  const WallObstacleConfig& wall = c.plant.obstacle;
  EXPECT_TRUE(wall.enabled);
  EXPECT_EQ(wall.point_m, Eigen::Vector2d(0.25, -0.1));
  EXPECT_EQ(wall.normal, Eigen::Vector2d(0.0, 2.0)) << "normalised where the wall is made, not here";
  EXPECT_EQ(wall.stiffness_N_m, 8000.0);
  EXPECT_EQ(wall.damping_N_s_m, 35.0);

  EXPECT_EQ(c.can.interface, "can1");
  EXPECT_EQ(c.can.bitrate_bps, 500000.0);
  EXPECT_EQ(c.can.protocol, "odrive");
  EXPECT_EQ(c.can.node_ids, (std::array<int, 3>{7, 8, 9}));
  EXPECT_EQ(c.can.gear_ratios, JointVector(9.0, 6.0, 1.0));
  EXPECT_EQ(c.can.directions, (std::array<int, 3>{-1, 1, -1}));
  EXPECT_EQ(c.can.zero_offsets_turns, JointVector(0.25, -0.5, 0.125));
  EXPECT_EQ(c.can.torque_limits_Nm, JointVector(10.0, 11.0, 2.0));
  EXPECT_EQ(c.bridge.command_timeout_ms, 40.0);
  EXPECT_EQ(c.bridge.idle_timeout_ms, 300.0);
  EXPECT_EQ(c.bridge.encoder_timeout_ms, 60.0);
  EXPECT_EQ(c.bridge.heartbeat_timeout_ms, 700.0);
  EXPECT_EQ(c.bridge.startup_timeout_ms, 3000.0);
  EXPECT_EQ(c.bridge.status_rate_hz, 5.0);
  EXPECT_EQ(c.safety.on_limit, LimitPolicy::Refuse);
  EXPECT_EQ(c.safety.conflict_window_ms, 150.0);
  EXPECT_EQ(c.realtime.mode, RealtimeMode::Auto);
  EXPECT_EQ(c.realtime.priority, 40);
  EXPECT_EQ(c.realtime.cpu, 1);
  EXPECT_EQ(c.realtime.plant_cpu, 0);
  EXPECT_EQ(c.realtime.controller_cpu, 1);
  EXPECT_EQ(c.realtime.bridge_cpu, 0);

  // The text sets every key, so every field differs from its default but the two that have only one choice.
  std::set<std::string> expected = allFields();
  expected.erase("can.protocol");
  expected.erase("dynamics.integrator");
  expected.erase("dynamics.rigid_body.links[2].com_y_m");  // given as a number: on the link's axis, as by default
  EXPECT_EQ(differences(c, defaults()), expected) << "changed: " << joined(differences(c, defaults()));
}

}  // namespace
}  // namespace arm
