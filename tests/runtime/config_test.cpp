// arm_runtime config: the shipped file, overrides from text and --set lines, and every error path.
#include "arm_runtime/config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "config_test_support.hpp"

#ifndef ARM_DEFAULT_CONFIG
#error "ARM_DEFAULT_CONFIG must be the path of config/arm.toml"
#endif
#ifndef ARM_PHYSICAL_CONFIG
#error "ARM_PHYSICAL_CONFIG must be the path of config/physical-arm.toml"
#endif

namespace arm {
namespace {

constexpr double kPiLiteral = 3.141592653589793;

// ---------------------------------------------------------------------------------------------
// The shipped file and the built-in defaults

TEST(ConfigDefaults, AreTheCourseValues) {
  const SystemConfig c = defaults();
  EXPECT_EQ(c.lcm.url, "");
  EXPECT_EQ(c.lcm.channel_prefix, "");
  EXPECT_DOUBLE_EQ(c.loop.rate_hz, 1000.0);
  EXPECT_DOUBLE_EQ(c.loop.period_s(), 0.001);
  EXPECT_EQ(c.geometry.link_lengths_m, (std::array<double, 3>{0.2, 0.2, 0.02}));
  EXPECT_EQ(c.geometry.tcp_offset_m, 0.0);
  EXPECT_EQ(c.limits.min_rad, JointVector::Constant(-kPiLiteral));
  EXPECT_EQ(c.limits.max_rad, JointVector::Constant(kPiLiteral));

  EXPECT_EQ(c.limits.velocity_max_rad_s, JointVector::Constant(4.0));

  // [dynamics]: the lecture's model, with the lecture's arm also as the rigid body.
  const DynamicsConfig& d = c.dynamics;
  EXPECT_EQ(d.model, DynamicsModelKind::Seed);
  EXPECT_DOUBLE_EQ(d.period_s, 0.001);
  EXPECT_DOUBLE_EQ(d.seed.period_s, 0.001);
  EXPECT_EQ(d.seed.link_lengths_m, (std::array<double, 3>{0.2, 0.2, 0.02}));
  EXPECT_EQ(d.seed.link2_mass_kg, 0.5);
  EXPECT_EQ(d.seed.link3_mass_kg, 0.5);
  EXPECT_EQ(d.seed.end_mass_kg, 0.5);
  EXPECT_EQ(d.seed.damping, 0.8);
  EXPECT_EQ(d.seed.gravity_m_s2, 9.81);
  EXPECT_EQ(d.rigid_body.link_lengths_m, (std::array<double, 3>{0.2, 0.2, 0.02}));
  for (int i = 0; i < kNumJoints; ++i) {
    SCOPED_TRACE("link " + std::to_string(i + 1));
    const RigidLink& link = d.rigid_body.links[static_cast<size_t>(i)];
    EXPECT_EQ(link.mass_kg, 0.5);
    EXPECT_EQ(link.com_m, c.geometry.link_lengths_m[static_cast<size_t>(i)]);  // a point mass at the link's end
    EXPECT_EQ(link.inertia_kg_m2, 0.0);
  }
  EXPECT_EQ(d.rigid_body.armature_kg_m2, JointVector::Zero());
  EXPECT_EQ(d.rigid_body.viscous_Nm_s_rad, JointVector::Zero());
  EXPECT_EQ(d.rigid_body.coulomb_Nm, JointVector::Zero());
  EXPECT_EQ(d.rigid_body.coulomb_smoothing_rad_s, 0.01);
  EXPECT_EQ(d.rigid_body.gravity_m_s2, 9.81);
  EXPECT_EQ(d.integrator, RigidBodyIntegrator::RungeKutta4);
  EXPECT_EQ(d.substeps, 4);
  // The default rigid body is the lecture's arm read as point masses (RigidBodyParams::lectureArm).
  const RigidBodyParams lecture = RigidBodyParams::lectureArm({0.2, 0.2, 0.02}, 0.5, 0.5, 0.5, 9.81);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(d.rigid_body.links[i].mass_kg, lecture.links[i].mass_kg);
    EXPECT_EQ(d.rigid_body.links[i].com_m, lecture.links[i].com_m);
    EXPECT_EQ(d.rigid_body.links[i].inertia_kg_m2, lecture.links[i].inertia_kg_m2);
  }

  EXPECT_EQ(c.plant.initial_position_rad, JointVector::Zero());
  EXPECT_EQ(c.plant.torque_limit_Nm, JointVector::Constant(20.0));
  EXPECT_EQ(c.plant.command_timeout_ms, 50.0);
  EXPECT_EQ(c.plant.lockstep_resend_ms, 20.0);
  EXPECT_EQ(c.plant.status_rate_hz, 10.0);
  // Every deviation is off: the plant is its model exactly.
  const PlantDeviations& dev = c.plant.deviations;
  EXPECT_EQ(dev.payload_kg, 0.0);
  EXPECT_EQ(dev.actuation_delay_us, 0.0);
  EXPECT_EQ(dev.encoder_counts_per_turn, 0);
  EXPECT_EQ(dev.position_noise_rad, 0.0);
  EXPECT_EQ(dev.velocity_noise_rad_s, 0.0);
  EXPECT_EQ(dev.noise_seed, 1);

  const JointControlConfig& jc = c.controller.joint_control;
  EXPECT_EQ(jc.velocity.kp, JointVector(400.0, 300.0, 10.0));
  EXPECT_EQ(jc.velocity.ki, JointVector(100.0, 100.0, 4.0));
  EXPECT_EQ(jc.velocity.torque_max_Nm, JointVector::Constant(20.0));
  EXPECT_EQ(jc.position_kp, JointVector::Constant(50.0));
  EXPECT_EQ(jc.velocity_max_rad_s, JointVector::Constant(2.0));
  for (const ProfileLimits* p : {&c.controller.pose_trajectory, &c.controller.joint_trajectory}) {
    EXPECT_EQ(p->max_velocity, 1.0);
    EXPECT_EQ(p->acceleration, 0.5);
    EXPECT_EQ(p->deceleration, 0.5);
  }
  EXPECT_EQ(c.controller.default_elbow, ElbowChoice::Up);
  EXPECT_EQ(c.controller.reached.position_m, 0.001);
  EXPECT_EQ(c.controller.reached.angle_rad, 0.002);
  EXPECT_EQ(c.controller.reached.velocity_rad_s, 0.01);
  EXPECT_EQ(c.controller.status_rate_hz, 20.0);
  EXPECT_EQ(c.controller.rejected_display_s, 1.0);
  EXPECT_EQ(c.controller.path_check_samples, 200);
  EXPECT_EQ(c.controller.state_timeout_ms, 50.0);
  EXPECT_EQ(c.controller.law, ControlLaw::Lecture);
  EXPECT_STREQ(toString(c.controller.law), "lecture");
  EXPECT_EQ(c.controller.worst_case_delay_ticks, 0);
  EXPECT_FALSE(c.controller.allow_unstable);
  EXPECT_EQ(c.controller.computed_torque.position_bandwidth_hz, JointVector::Constant(4.0));
  EXPECT_EQ(c.controller.computed_torque.velocity_bandwidth_hz, JointVector::Constant(20.0));
  EXPECT_EQ(c.controller.computed_torque.integral_bandwidth_hz, JointVector::Constant(2.0));
  EXPECT_EQ(c.safety.on_limit, LimitPolicy::Clamp);
  EXPECT_EQ(c.safety.conflict_window_ms, 100.0);
  EXPECT_FALSE(c.realtime.enabled);  // real time is opt-in
  EXPECT_EQ(c.realtime.priority, 80);
  EXPECT_EQ(c.realtime.cpu, -1);
}

TEST(ConfigDefaults, ShippedFileEqualsBuiltInDefaultsFieldByField) {
  const SystemConfig from_file = loadConfigFile(ARM_DEFAULT_CONFIG);
  EXPECT_EQ(differences(from_file, defaults()), std::set<std::string>{})
      << "fields that differ: " << joined(differences(from_file, defaults()));
}

TEST(ConfigDefaults, FieldComparisonSeesEveryOverride) {
  // The comparison above is only as good as its field list: a change to one key shows up as that field.
  SystemConfig changed = defaults();
  changed.controller.reached.velocity_rad_s = 0.5;
  changed.dynamics.seed.gravity_m_s2 = 1.62;
  changed.dynamics.rigid_body.links[2].inertia_kg_m2 = 1e-6;
  changed.plant.deviations.noise_seed = 9;
  EXPECT_EQ(differences(changed, defaults()),
            (std::set<std::string>{"controller.reached.velocity_rad_s", "dynamics.seed.gravity_m_s2",
                                   "dynamics.rigid_body.links[2].inertia_kg_m2", "plant.deviations.noise_seed"}));
}

TEST(ConfigDefaults, PhysicalArmFileParses) {
  const SystemConfig c = loadConfigFile(ARM_PHYSICAL_CONFIG);
  EXPECT_EQ(c.dynamics.model, DynamicsModelKind::RigidBody);
  EXPECT_STREQ(toString(c.dynamics.model), "rigid_body");
  EXPECT_EQ(c.controller.law, ControlLaw::ComputedTorque);
  EXPECT_STREQ(toString(c.controller.law), "computed_torque");
  EXPECT_EQ(c.plant.deviations.actuation_delay_us, 1000.0);
  EXPECT_EQ(c.controller.worst_case_delay_ticks, 2);
  // Its friction is the lecture's damping read as a joint torque, b L^2, and a little Coulomb friction.
  const DynamicsConfig& d = c.dynamics;
  for (int i = 0; i < kNumJoints; ++i) {
    const double length = c.geometry.link_lengths_m[static_cast<size_t>(i)];
    EXPECT_DOUBLE_EQ(d.rigid_body.viscous_Nm_s_rad[i], d.seed.damping * length * length) << "joint " << i + 1;
  }
  EXPECT_EQ(d.rigid_body.coulomb_Nm, JointVector(0.02, 0.02, 0.0005));
  // Actuators sized to the arm, the same in the plant, the bridge and the controller.
  EXPECT_EQ(c.plant.torque_limit_Nm, JointVector(10.0, 5.0, 0.5));
  EXPECT_EQ(c.can.torque_limits_Nm, c.plant.torque_limit_Nm);
  EXPECT_EQ(c.controller.joint_control.velocity.torque_max_Nm, c.plant.torque_limit_Nm);
  // Everything else is the default: the file says only what makes it the physical arm.
  EXPECT_EQ(differences(c, defaults()),
            (std::set<std::string>{"dynamics.model", "dynamics.rigid_body.viscous_Nm_s_rad",
                                   "dynamics.rigid_body.coulomb_Nm", "plant.deviations.actuation_delay_us",
                                   "controller.law", "controller.worst_case_delay_ticks", "plant.torque_limit_Nm",
                                   "can.torque_limits_Nm", "controller.joint_control.velocity.torque_max_Nm"}))
      << joined(differences(c, defaults()));
}

// ---------------------------------------------------------------------------------------------
// Values from TOML text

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
link_com_m = [0.15, 0.125, 0.05]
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
enabled = true
priority = 40
cpu = 1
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
  for (size_t i = 0; i < 3; ++i) {
    SCOPED_TRACE("link " + std::to_string(i + 1));
    EXPECT_EQ(d.rigid_body.links[i].mass_kg, mass[i]);
    EXPECT_EQ(d.rigid_body.links[i].com_m, com[i]);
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
  EXPECT_TRUE(c.realtime.enabled);
  EXPECT_EQ(c.realtime.priority, 40);
  EXPECT_EQ(c.realtime.cpu, 1);

  // The text sets every key, so every field differs from its default but the two that have only one choice.
  std::set<std::string> expected = allFields();
  expected.erase("can.protocol");
  expected.erase("dynamics.integrator");
  EXPECT_EQ(differences(c, defaults()), expected) << "changed: " << joined(differences(c, defaults()));
}

struct SingleKeyCase {
  std::string text;
  std::set<std::string> changed;  // fields of SystemConfig that must differ from the defaults, and no others
};

TEST(ConfigText, EachKeyChangesOnlyItsOwnField) {
  const std::vector<SingleKeyCase> cases = {
      {"[lcm]\nurl = \"udpm://239.255.76.67:7667?ttl=1\"", {"lcm.url"}},
      {"[lcm]\nchannel_prefix = \"B_\"", {"lcm.channel_prefix"}},
      {"[loop]\nrate_hz = 250.0", {"loop.rate_hz", "dynamics.period_s", "dynamics.seed.period_s"}},
      // A link's centre of mass defaults to its length: the lecture's point mass at the link's end.
      {"[arm]\nlink_lengths_m = [0.3, 0.2, 0.02]",
       {"geometry.link_lengths_m", "dynamics.seed.link_lengths_m", "dynamics.rigid_body.link_lengths_m",
        "dynamics.rigid_body.links[0].com_m"}},
      {"[arm]\ntcp_offset_m = 0.05", {"geometry.tcp_offset_m"}},
      {"[arm]\njoint_min_rad = [-1.0, -3.0, -3.0]", {"limits.min_rad"}},
      {"[arm]\njoint_max_rad = [1.0, 3.0, 3.0]", {"limits.max_rad"}},
      {"[arm]\njoint_velocity_limit_rad_s = [4.0, 4.0, 1.0]", {"limits.velocity_max_rad_s"}},
      {"[dynamics]\nmodel = \"rigid_body\"", {"dynamics.model"}},
      {"[dynamics]\nmodel = \"seed\"", {}},
      {"[dynamics]\ngravity_m_s2 = -9.81", {"dynamics.seed.gravity_m_s2", "dynamics.rigid_body.gravity_m_s2"}},
      {"[dynamics.seed]\nlink2_mass_kg = 0.9", {"dynamics.seed.link2_mass_kg"}},
      {"[dynamics.seed]\nlink3_mass_kg = 0.9", {"dynamics.seed.link3_mass_kg"}},
      {"[dynamics.seed]\nend_mass_kg = 0.9", {"dynamics.seed.end_mass_kg"}},
      {"[dynamics.seed]\ndamping = 0.0", {"dynamics.seed.damping"}},
      {"[dynamics.rigid_body]\nlink_mass_kg = [0.5, 0.7, 0.5]", {"dynamics.rigid_body.links[1].mass_kg"}},
      {"[dynamics.rigid_body]\nlink_com_m = [0.1, 0.2, 0.02]", {"dynamics.rigid_body.links[0].com_m"}},
      {"[dynamics.rigid_body]\nlink_com_m = [0.2, 0.2, 0.01]", {"dynamics.rigid_body.links[2].com_m"}},
      {"[dynamics.rigid_body]\nlink_inertia_kg_m2 = [0.0, 0.0, 1e-5]", {"dynamics.rigid_body.links[2].inertia_kg_m2"}},
      {"[dynamics.rigid_body]\narmature_kg_m2 = [0.01, 0.0, 0.0]", {"dynamics.rigid_body.armature_kg_m2"}},
      {"[dynamics.rigid_body]\nviscous_friction_Nm_s_rad = [0.0, 0.1, 0.0]", {"dynamics.rigid_body.viscous_Nm_s_rad"}},
      {"[dynamics.rigid_body]\ncoulomb_friction_Nm = [0.0, 0.0, 0.1]", {"dynamics.rigid_body.coulomb_Nm"}},
      {"[dynamics.rigid_body]\ncoulomb_smoothing_rad_s = 0.1", {"dynamics.rigid_body.coulomb_smoothing_rad_s"}},
      {"[dynamics.rigid_body]\nintegrator = \"rk4\"", {}},
      {"[dynamics.rigid_body]\nsubsteps = 1", {"dynamics.substeps"}},
      {"[plant]\npayload_kg = 0.1", {"plant.deviations.payload_kg"}},
      {"[plant]\nactuation_delay_us = 500", {"plant.deviations.actuation_delay_us"}},
      {"[plant]\nactuation_delay_us = 50000", {"plant.deviations.actuation_delay_us"}},  // 50 ticks: the most
      {"[plant]\nencoder_counts_per_turn = 4096", {"plant.deviations.encoder_counts_per_turn"}},
      {"[plant]\nposition_noise_rad = 1e-4", {"plant.deviations.position_noise_rad"}},
      {"[plant]\nvelocity_noise_rad_s = 1e-3", {"plant.deviations.velocity_noise_rad_s"}},
      {"[plant]\nnoise_seed = 0", {"plant.deviations.noise_seed"}},
      {"[plant]\ninitial_position_rad = [0.0, 0.5, 0.0]", {"plant.initial_position_rad"}},
      {"[plant]\ncommand_timeout_ms = 10.0", {"plant.command_timeout_ms"}},
      {"[plant]\nlockstep_resend_ms = 1.0", {"plant.lockstep_resend_ms"}},
      {"[plant]\nstatus_rate_hz = 1.0", {"plant.status_rate_hz"}},
      {"[plant]\ntorque_limit_Nm = [5.0, 5.0, 5.0]", {"plant.torque_limit_Nm"}},
      {"[plant.can]\nheartbeat_rate_hz = 20.0", {"plant.can.heartbeat_rate_hz"}},
      {"[plant.can]\nencoder_rate_hz = 500.0", {"plant.can.encoder_rate_hz"}},
      {"[plant.can]\nwatchdog_timeout_ms = 250.0", {"plant.can.watchdog_timeout_ms"}},
      {"[can]\ninterface = \"can0\"", {"can.interface"}},
      {"[can]\nbitrate_bps = 500000", {"can.bitrate_bps"}},
      {"[can]\nprotocol = \"odrive\"", {}},
      {"[can]\nnode_ids = [4, 5, 6]", {"can.node_ids"}},
      {"[can]\ndirections = [1, -1, 1]", {"can.directions"}},
      {"[can]\ngear_ratios = [9.0, 9, 1]", {"can.gear_ratios"}},
      {"[can]\nzero_offsets_turns = [0.0, 0.5, 0.0]", {"can.zero_offsets_turns"}},
      {"[can]\ntorque_limit_Nm = [20.0, 20.0, 2.0]", {"can.torque_limits_Nm"}},
      {"[bridge]\ncommand_timeout_ms = 20", {"bridge.command_timeout_ms"}},
      {"[bridge]\nidle_timeout_ms = 500", {"bridge.idle_timeout_ms"}},
      {"[bridge]\nencoder_timeout_ms = 20", {"bridge.encoder_timeout_ms"}},
      {"[bridge]\nheartbeat_timeout_ms = 1000", {"bridge.heartbeat_timeout_ms"}},
      {"[bridge]\nstartup_timeout_ms = 5000", {"bridge.startup_timeout_ms"}},
      {"[bridge]\nstatus_rate_hz = 1", {"bridge.status_rate_hz"}},
      {"[safety]\non_limit = \"refuse\"", {"safety.on_limit"}},
      {"[safety]\nconflict_window_ms = 250", {"safety.conflict_window_ms"}},
      {"[realtime]\nenabled = true", {"realtime.enabled"}},
      {"[realtime]\npriority = 40", {"realtime.priority"}},
      {"[realtime]\ncpu = 1", {"realtime.cpu"}},
      {"[controller]\nlaw = \"computed_torque\"", {"controller.law"}},
      {"[controller]\nlaw = \"lecture\"", {}},
      {"[controller]\nworst_case_delay_ticks = 2", {"controller.worst_case_delay_ticks"}},
      {"[controller]\nallow_unstable = true", {"controller.allow_unstable"}},
      {"[controller]\nstate_timeout_ms = 100", {"controller.state_timeout_ms"}},
      {"[controller.computed_torque]\nposition_bandwidth_hz = [4.0, 4.0, 2.0]",
       {"controller.computed_torque.position_bandwidth_hz"}},
      {"[controller.computed_torque]\nvelocity_bandwidth_hz = [10.0, 20.0, 20.0]",
       {"controller.computed_torque.velocity_bandwidth_hz"}},
      {"[controller.computed_torque]\nintegral_bandwidth_hz = [2.0, 1.0, 2.0]",
       {"controller.computed_torque.integral_bandwidth_hz"}},
      {"[controller]\nvelocity_kp = [1.0, 300.0, 10.0]", {"controller.joint_control.velocity.kp"}},
      {"[controller]\nvelocity_ki = [0.0, 100.0, 4.0]", {"controller.joint_control.velocity.ki"}},
      {"[controller]\ntorque_limit_Nm = [20.0, 20.0, 5.0]", {"controller.joint_control.velocity.torque_max_Nm"}},
      {"[controller]\nposition_kp = [50.0, 20.0, 50.0]", {"controller.joint_control.position_kp"}},
      {"[controller]\nvelocity_limit_rad_s = [2.0, 2.0, 0.5]", {"controller.joint_control.velocity_max_rad_s"}},
      {"[controller]\nelbow = \"down\"", {"controller.default_elbow"}},
      {"[controller]\nstatus_rate_hz = 50.0", {"controller.status_rate_hz"}},
      {"[controller]\nrejected_display_s = 2.0", {"controller.rejected_display_s"}},
      {"[controller]\npath_check_samples = 2", {"controller.path_check_samples"}},
      {"[controller.pose_trajectory]\nmax_velocity = 0.2", {"controller.pose_trajectory.max_velocity"}},
      {"[controller.pose_trajectory]\nacceleration = 0.2", {"controller.pose_trajectory.acceleration"}},
      {"[controller.pose_trajectory]\ndeceleration = 0.2", {"controller.pose_trajectory.deceleration"}},
      {"[controller.joint_trajectory]\nmax_velocity = 0.2", {"controller.joint_trajectory.max_velocity"}},
      {"[controller.joint_trajectory]\nacceleration = 0.2", {"controller.joint_trajectory.acceleration"}},
      {"[controller.joint_trajectory]\ndeceleration = 0.2", {"controller.joint_trajectory.deceleration"}},
      {"[controller.reached]\nposition_tolerance_m = 0.01", {"controller.reached.position_m"}},
      {"[controller.reached]\nangle_tolerance_rad = 0.01", {"controller.reached.angle_rad"}},
      {"[controller.reached]\nvelocity_tolerance_rad_s = 0.1", {"controller.reached.velocity_rad_s"}},
  };
  const SystemConfig base = defaults();
  for (const auto& c : cases) {
    SCOPED_TRACE(c.text);
    SystemConfig parsed;
    ASSERT_NO_THROW(parsed = parseConfig(c.text, "one_key.toml"));
    EXPECT_EQ(differences(parsed, base), c.changed) << "changed: " << joined(differences(parsed, base));
  }
}

TEST(ConfigText, IntegersAreAcceptedWhereFloatsAreExpected) {
  const SystemConfig c = parseConfig(R"(
[loop]
rate_hz = 500
[arm]
link_lengths_m = [1, 2, 1]
joint_min_rad = [-3, -3, -3]
joint_max_rad = [3, 3, 3]
[dynamics]
gravity_m_s2 = 10
[dynamics.seed]
damping = 0
[dynamics.rigid_body]
link_mass_kg = [1, 2, 0]
link_com_m = [1, 1, 0]
coulomb_smoothing_rad_s = 1
[plant]
payload_kg = 1
actuation_delay_us = 1500
[controller]
torque_limit_Nm = [30, 25, 0.5]
[controller.computed_torque]
velocity_bandwidth_hz = [10, 20, 30]
[controller.reached]
position_tolerance_m = 1
)",
                                     "ints.toml");
  EXPECT_EQ(c.loop.rate_hz, 500.0);
  EXPECT_DOUBLE_EQ(c.dynamics.seed.period_s, 0.002);
  EXPECT_EQ(c.dynamics.rigid_body.links[1].mass_kg, 2.0);
  EXPECT_EQ(c.dynamics.rigid_body.links[2].mass_kg, 0.0);
  EXPECT_EQ(c.dynamics.rigid_body.links[0].com_m, 1.0);
  EXPECT_EQ(c.dynamics.rigid_body.coulomb_smoothing_rad_s, 1.0);
  EXPECT_EQ(c.plant.deviations.payload_kg, 1.0);
  EXPECT_EQ(c.plant.deviations.actuation_delay_us, 1500.0);
  EXPECT_EQ(c.controller.computed_torque.velocity_bandwidth_hz, JointVector(10.0, 20.0, 30.0));
  EXPECT_EQ(c.geometry.link_lengths_m, (std::array<double, 3>{1.0, 2.0, 1.0}));
  EXPECT_EQ(c.limits.min_rad, JointVector::Constant(-3.0));
  EXPECT_EQ(c.limits.max_rad, JointVector::Constant(3.0));
  EXPECT_EQ(c.dynamics.seed.damping, 0.0);
  EXPECT_EQ(c.dynamics.seed.gravity_m_s2, 10.0);
  EXPECT_EQ(c.dynamics.rigid_body.gravity_m_s2, 10.0);
  EXPECT_EQ(c.controller.joint_control.velocity.torque_max_Nm, JointVector(30.0, 25.0, 0.5));
  EXPECT_EQ(c.controller.reached.position_m, 1.0);
}

TEST(ConfigText, EmptyTablesKeepTheDefaults) {
  const SystemConfig c = parseConfig(
      "[lcm]\n[loop]\n[arm]\n[dynamics]\n[dynamics.seed]\n[dynamics.rigid_body]\n[plant]\n[plant.can]\n"
      "[controller]\n[controller.computed_torque]\n[controller.pose_trajectory]\n[controller.joint_trajectory]\n"
      "[controller.reached]\n[can]\n[bridge]\n[safety]\n[realtime]\n",
      "empty.toml");
  EXPECT_EQ(differences(c, defaults()), std::set<std::string>{}) << joined(differences(c, defaults()));
}

// ---------------------------------------------------------------------------------------------
// --set overrides

TEST(ConfigOverrides, ApplyOverTheShippedFile) {
  const SystemConfig c = loadConfigFile(ARM_DEFAULT_CONFIG, {"controller.elbow = \"down\"", "loop.rate_hz = 500"});
  EXPECT_EQ(c.controller.default_elbow, ElbowChoice::Down);
  EXPECT_EQ(c.loop.rate_hz, 500.0);
  EXPECT_DOUBLE_EQ(c.dynamics.seed.period_s, 0.002);
  EXPECT_EQ(differences(c, defaults()), (std::set<std::string>{"controller.default_elbow", "loop.rate_hz",
                                                               "dynamics.period_s", "dynamics.seed.period_s"}))
      << joined(differences(c, defaults()));
}

TEST(ConfigOverrides, SetTheDynamicsAndTheDeviations) {
  const SystemConfig c = parseConfig("", "defaults",
                                     {"dynamics.model = \"rigid_body\"", "plant.actuation_delay_us = 500",
                                      "dynamics.rigid_body.link_inertia_kg_m2 = [0.0, 1e-4, 0.0]",
                                      "dynamics.seed.end_mass_kg = 0.6", "controller.law = \"computed_torque\""});
  EXPECT_EQ(c.dynamics.model, DynamicsModelKind::RigidBody);
  EXPECT_EQ(c.plant.deviations.actuation_delay_us, 500.0);
  EXPECT_EQ(c.dynamics.rigid_body.links[1].inertia_kg_m2, 1e-4);
  EXPECT_EQ(c.dynamics.seed.end_mass_kg, 0.6);
  EXPECT_EQ(c.controller.law, ControlLaw::ComputedTorque);
  EXPECT_EQ(differences(c, defaults()),
            (std::set<std::string>{"dynamics.model", "plant.deviations.actuation_delay_us",
                                   "dynamics.rigid_body.links[1].inertia_kg_m2", "dynamics.seed.end_mass_kg",
                                   "controller.law"}))
      << joined(differences(c, defaults()));
}

TEST(ConfigOverrides, TurnThePhysicalArmBackIntoTheLecturesOne) {
  const SystemConfig c = loadConfigFile(ARM_PHYSICAL_CONFIG, {"dynamics.model = \"seed\"",
                                                              "controller.law = \"lecture\"",
                                                              "plant.actuation_delay_us = 0"});
  EXPECT_EQ(c.dynamics.model, DynamicsModelKind::Seed);
  EXPECT_EQ(c.controller.law, ControlLaw::Lecture);
  EXPECT_EQ(c.plant.deviations.actuation_delay_us, 0.0);
  EXPECT_EQ(c.controller.worst_case_delay_ticks, 2);  // from the file
}

TEST(ConfigText, RigidBodyJointNeedsOnlySomeInertia) {
  // Massless links are fine when each joint still moves an inertia or an armature.
  const SystemConfig c = parseConfig(R"(
[dynamics]
model = "rigid_body"
[dynamics.rigid_body]
link_mass_kg = [0.0, 0.0, 0.0]
armature_kg_m2 = [1e-4, 1e-4, 1e-4]
)",
                                     "armature.toml");
  EXPECT_EQ(c.dynamics.rigid_body.armature_kg_m2, JointVector::Constant(1e-4));
  // Link 3's inertia alone is not enough: every joint then turns the same body the same way, and M(q) has
  // rank 1 (joint 1 and joint 3 cannot be told apart).
  EXPECT_THROW(parseConfig("[dynamics]\nmodel = \"rigid_body\"\n[dynamics.rigid_body]\nlink_mass_kg = [0.0, 0.0, 0.0]\n"
                           "link_inertia_kg_m2 = [0.0, 0.0, 1e-5]\n",
                           "inertia.toml"),
               ConfigError);
  // An inertia on every link is.
  const SystemConfig inertia_only = parseConfig(
      "[dynamics]\nmodel = \"rigid_body\"\n[dynamics.rigid_body]\nlink_mass_kg = [0.0, 0.0, 0.0]\n"
      "link_inertia_kg_m2 = [1e-4, 1e-4, 1e-5]\n",
      "inertia.toml");
  EXPECT_EQ(inertia_only.dynamics.rigid_body.links[2].inertia_kg_m2, 1e-5);
  // The seed model does not read [dynamics.rigid_body], so there massless links are not checked.
  EXPECT_NO_THROW(parseConfig("[dynamics.rigid_body]\nlink_mass_kg = [0.0, 0.0, 0.0]", "seed.toml"));
}

TEST(ConfigOverrides, ReplaceValuesFromTheText) {
  const SystemConfig c = parseConfig("[controller]\nelbow = \"nearest\"\n[loop]\nrate_hz = 200.0\n", "file.toml",
                                     {"controller.elbow = \"down\"", "loop.rate_hz = 500"});
  EXPECT_EQ(c.controller.default_elbow, ElbowChoice::Down);
  EXPECT_EQ(c.loop.rate_hz, 500.0);
}

TEST(ConfigOverrides, NestedKeysMergeWithTheFile) {
  const std::string text = R"(
[controller]
elbow = "nearest"
velocity_kp = [1.0, 2.0, 3.0]
[controller.reached]
position_tolerance_m = 0.005
velocity_tolerance_rad_s = 0.05
)";
  const SystemConfig c = parseConfig(text, "file.toml",
                                     {"controller.reached.angle_tolerance_rad = 0.01",
                                      "controller.reached.velocity_tolerance_rad_s = 0.07",
                                      "controller.status_rate_hz = 40"});
  // From the file, untouched by the overrides beside them:
  EXPECT_EQ(c.controller.default_elbow, ElbowChoice::Nearest);
  EXPECT_EQ(c.controller.joint_control.velocity.kp, JointVector(1.0, 2.0, 3.0));
  EXPECT_EQ(c.controller.reached.position_m, 0.005);
  // From the overrides:
  EXPECT_EQ(c.controller.reached.angle_rad, 0.01);
  EXPECT_EQ(c.controller.reached.velocity_rad_s, 0.07);
  EXPECT_EQ(c.controller.status_rate_hz, 40.0);
  // Everything else keeps its default.
  EXPECT_EQ(c.controller.pose_trajectory.max_velocity, 1.0);
  EXPECT_EQ(c.loop.rate_hz, 1000.0);
}

TEST(ConfigOverrides, LaterOverridesWin) {
  const SystemConfig c = parseConfig("", "defaults", {"loop.rate_hz = 500", "loop.rate_hz = 250"});
  EXPECT_EQ(c.loop.rate_hz, 250.0);
}

TEST(ConfigOverrides, AreCheckedLikeTheFile) {
  const std::string bad_value = configError("", {"loop.rate_hz = 0"});
  EXPECT_NE(bad_value.find("'loop.rate_hz'"), std::string::npos) << bad_value;
  const std::string unknown = configError("", {"plant.foo = 1"});
  EXPECT_NE(unknown.find("'plant.foo'"), std::string::npos) << unknown;
  const std::string elbow = configError("", {"controller.elbow = \"left\""});
  EXPECT_NE(elbow.find("'controller.elbow'"), std::string::npos) << elbow;
  EXPECT_NE(elbow.find("left"), std::string::npos) << elbow;
}

TEST(ConfigOverrides, BadSetLineNamesTheLine) {
  for (const std::string line : {"loop.rate_hz", "loop.rate_hz =", "= 5", "controller.elbow = down",
                                 "loop.rate_hz = 5 6"}) {
    SCOPED_TRACE(line);
    const std::string message = configError("", {line});
    EXPECT_NE(message.find("--set '" + line + "'"), std::string::npos) << message;
  }
}

// ---------------------------------------------------------------------------------------------
// Errors: each names the full dotted key and the bad value

struct ErrorCase {
  std::string text;
  std::vector<std::string> must_contain;
};

TEST(ConfigErrors, NameTheKeyAndTheValue) {
  const std::vector<ErrorCase> cases = {
      // Unknown keys, at the top level and nested.
      {"foo = 1", {"'foo'", "1"}},
      {"[bogus]\nx = 1", {"'bogus'"}},
      {"[plant]\nfoo = 3", {"'plant.foo'", "3"}},
      {"[lcm]\nport = 7667", {"'lcm.port'", "7667"}},
      {"[controller.reached]\nbogus = 2.5", {"'controller.reached.bogus'", "2.5"}},
      {"[controller.pose_trajectory]\njerk = 7", {"'controller.pose_trajectory.jerk'", "7"}},
      {"[controller]\nreached.bogus = \"x\"", {"'controller.reached.bogus'", "\"x\""}},
      // Wrong types.
      {"[loop]\nrate_hz = \"fast\"", {"'loop.rate_hz'", "\"fast\""}},
      {"[loop]\nrate_hz = true", {"'loop.rate_hz'", "true"}},
      {"[arm]\nlink_lengths_m = [0.2, 0.2]", {"'arm.link_lengths_m'", "0.2"}},
      {"[arm]\nlink_lengths_m = 0.2", {"'arm.link_lengths_m'", "0.2"}},
      {"[arm]\nlink_lengths_m = [0.2, 0.2, 0.02, 0.1]", {"'arm.link_lengths_m'", "0.1"}},
      {"[plant]\ninitial_position_rad = [0.0, \"x\", 0.0]", {"'plant.initial_position_rad[1]'", "\"x\""}},
      {"[lcm]\nurl = 5", {"'lcm.url'", "5"}},
      {"loop = 5", {"'loop'", "5"}},
      {"[controller]\nreached = 1", {"'controller.reached'", "1"}},
      {"[controller]\nelbow = 1", {"'controller.elbow'", "1"}},
      {"[controller]\npath_check_samples = 20.5", {"'controller.path_check_samples'", "20.5"}},
      // Impossible values.
      {"[arm]\nlink_lengths_m = [0.2, -0.2, 0.02]", {"'arm.link_lengths_m[1]'", "-0.2"}},
      {"[arm]\nlink_lengths_m = [0.0, 0.2, 0.02]", {"'arm.link_lengths_m[0]'", "0"}},
      {"[arm]\ntcp_offset_m = -0.01", {"'arm.tcp_offset_m'", "-0.01"}},
      {"[loop]\nrate_hz = 0", {"'loop.rate_hz'", "got 0"}},
      {"[loop]\nrate_hz = -5", {"'loop.rate_hz'", "-5"}},
      {"[loop]\nrate_hz = nan", {"'loop.rate_hz'", "nan"}},
      {"[loop]\nrate_hz = inf", {"'loop.rate_hz'", "inf"}},
      {"[controller]\ntorque_limit_Nm = [20.0, 0.0, 20.0]", {"'controller.torque_limit_Nm[1]'", "0.0"}},
      {"[controller]\ntorque_limit_Nm = [20, 20, 0]", {"'controller.torque_limit_Nm[2]'", "0"}},
      {"[controller]\nvelocity_limit_rad_s = [2.0, 2.0, -1.0]", {"'controller.velocity_limit_rad_s[2]'", "-1"}},
      {"[controller]\nvelocity_kp = [-1.0, 300.0, 10.0]", {"'controller.velocity_kp[0]'", "-1"}},
      {"[dynamics.seed]\nlink2_mass_kg = 0", {"'dynamics.seed.link2_mass_kg'", "0"}},
      {"[dynamics.seed]\ndamping = -0.1", {"'dynamics.seed.damping'", "-0.1"}},
      {"[plant]\ncommand_timeout_ms = 0", {"'plant.command_timeout_ms'", "0"}},
      // [dynamics]: the model, and the rigid body's parameters.
      {"[dynamics]\nmodel = \"coupled\"", {"'dynamics.model'", "\"coupled\""}},
      {"[dynamics]\nmodel = \"banana\"", {"'dynamics.model'", "\"banana\"", "\"seed\"", "\"rigid_body\""}},
      {"[dynamics]\nmodel = 1", {"'dynamics.model'", "1"}},
      {"[dynamics]\ngravity_m_s2 = nan", {"'dynamics.gravity_m_s2'", "nan"}},
      {"[dynamics]\nbogus = 1", {"'dynamics.bogus'", "not a known setting"}},
      {"[dynamics.seed]\nmodel = \"seed\"", {"'dynamics.seed.model'", "not a known setting"}},
      {"[dynamics.rigid_body]\nlink_com_m = [0.2, 0.25, 0.02]",
       {"'dynamics.rigid_body.link_com_m[1]'", "0.25", "at most", "0.2"}},
      {"[dynamics.rigid_body]\nlink_com_m = [0.2, 0.2, 0.03]", {"'dynamics.rigid_body.link_com_m[2]'", "0.03"}},
      {"[dynamics.rigid_body]\nlink_com_m = [-0.1, 0.2, 0.02]", {"'dynamics.rigid_body.link_com_m[0]'", "-0.1"}},
      {"[dynamics.rigid_body]\nlink_mass_kg = [0.5, -0.5, 0.5]", {"'dynamics.rigid_body.link_mass_kg[1]'", "-0.5"}},
      {"[dynamics.rigid_body]\nlink_inertia_kg_m2 = [0.0, 0.0, -1e-3]",
       {"'dynamics.rigid_body.link_inertia_kg_m2[2]'", "-0.001"}},
      {"[dynamics.rigid_body]\narmature_kg_m2 = [0.0, -1.0, 0.0]", {"'dynamics.rigid_body.armature_kg_m2[1]'", "-1"}},
      {"[dynamics.rigid_body]\nviscous_friction_Nm_s_rad = [-0.1, 0.0, 0.0]",
       {"'dynamics.rigid_body.viscous_friction_Nm_s_rad[0]'", "-0.1"}},
      {"[dynamics.rigid_body]\ncoulomb_friction_Nm = [0.0, 0.0, inf]",
       {"'dynamics.rigid_body.coulomb_friction_Nm[2]'", "inf"}},
      {"[dynamics.rigid_body]\ncoulomb_smoothing_rad_s = 0", {"'dynamics.rigid_body.coulomb_smoothing_rad_s'", "0"}},
      {"[dynamics.rigid_body]\nintegrator = \"euler\"", {"'dynamics.rigid_body.integrator'", "\"euler\"", "\"rk4\""}},
      {"[dynamics.rigid_body]\nsubsteps = 0", {"'dynamics.rigid_body.substeps'", "0"}},
      {"[dynamics.rigid_body]\nsubsteps = 2.5", {"'dynamics.rigid_body.substeps'", "2.5"}},
      {"[dynamics.rigid_body]\nlink_mass = [1.0, 1.0, 1.0]", {"'dynamics.rigid_body.link_mass'", "not a known setting"}},
      {"[dynamics.rigid_body]\ndamping = 0.8", {"'dynamics.rigid_body.damping'", "not a known setting", "0.8"}},
      // A rigid body joint that moves no inertia cannot be simulated (its mass matrix is singular).
      {"[dynamics]\nmodel = \"rigid_body\"\n[dynamics.rigid_body]\nlink_mass_kg = [0.0, 0.0, 0.0]",
       {"dynamics.rigid_body", "singular", "no inertia"}},
      {"[dynamics]\nmodel = \"rigid_body\"\n[dynamics.rigid_body]\nlink_mass_kg = [0.5, 0.5, 0.0]",
       {"dynamics.rigid_body", "singular", "no inertia"}},
      {"[dynamics]\nmodel = \"rigid_body\"\n[dynamics.rigid_body]\nlink_com_m = [0.2, 0.2, 0.0]",
       {"dynamics.rigid_body", "singular", "no inertia"}},
      // Every diagonal entry is positive, yet two point masses on one line leave a joint without inertia
      // wherever the arm is stretched: singular somewhere is refused too.
      {"[dynamics]\nmodel = \"rigid_body\"\n[dynamics.rigid_body]\nlink_mass_kg = [0.0, 0.5, 0.5]",
       {"dynamics.rigid_body", "singular at q2 ", "deg, q3 "}},
      {"[dynamics]\nmodel = \"rigid_body\"\n[dynamics.rigid_body]\nlink_com_m = [0.0, 0.2, 0.02]",
       {"dynamics.rigid_body", "singular"}},
      // Coulomb friction smoothed so sharply that RK4 at the substep would diverge near rest.
      {"[dynamics]\nmodel = \"rigid_body\"\n[dynamics.rigid_body]\ncoulomb_friction_Nm = [0.02, 0.02, 0.0005]\n"
       "coulomb_smoothing_rad_s = 0.0001",
       {"'dynamics.rigid_body.coulomb_smoothing_rad_s' (0.0001)", "'substeps' (4)", "joint 1", "too stiff"}},
      // The seed model's explicit Euler with a damping it cannot step.
      {"[dynamics.seed]\ndamping = 200000.0", {"'dynamics.seed.damping'", "200000", "joint 1", "below 2"}},
      // The keys that moved from [plant] to [dynamics] and [dynamics.seed] are unknown where they were.
      {"[plant]\nmodel = \"seed\"", {"'plant.model'", "has moved", "'dynamics.model'", "\"seed\""}},
      {"[plant]\nlink2_mass_kg = 0.5", {"'plant.link2_mass_kg'", "has moved", "'dynamics.seed.link2_mass_kg'"}},
      {"[plant]\nlink3_mass_kg = 0.5", {"'plant.link3_mass_kg'", "has moved", "'dynamics.seed.link3_mass_kg'"}},
      {"[plant]\nend_mass_kg = 0.5", {"'plant.end_mass_kg'", "has moved", "'dynamics.seed.end_mass_kg'"}},
      {"[plant]\ndamping = 0.8", {"'plant.damping'", "has moved", "'dynamics.seed.damping'"}},
      {"[plant]\ngravity_m_s2 = 9.81", {"'plant.gravity_m_s2'", "has moved", "'dynamics.gravity_m_s2'"}},
      // [plant] deviations.
      {"[plant]\npayload_kg = -0.1", {"'plant.payload_kg'", "-0.1"}},
      {"[plant]\nactuation_delay_us = -1", {"'plant.actuation_delay_us'", "-1"}},
      {"[plant]\nactuation_delay_us = 1e9", {"'plant.actuation_delay_us'", "at most 50 ticks", "1000000000"}},
      {"[plant]\nactuation_delay_us = 50001", {"'plant.actuation_delay_us'", "at most 50 ticks", "50001"}},
      {"[loop]\nrate_hz = 2000\n[plant]\nactuation_delay_us = 30000",  // 50 ticks are 25 ms at 2 kHz
       {"'plant.actuation_delay_us'", "at most 50 ticks", "25000", "30000"}},
      {"[plant]\nactuation_delay_us = \"1 ms\"", {"'plant.actuation_delay_us'", "\"1 ms\""}},
      {"[plant]\nencoder_counts_per_turn = -5", {"'plant.encoder_counts_per_turn'", "-5"}},
      {"[plant]\nencoder_counts_per_turn = 4096.5", {"'plant.encoder_counts_per_turn'", "4096.5"}},
      {"[plant]\nposition_noise_rad = -1e-3", {"'plant.position_noise_rad'", "-0.001"}},
      {"[plant]\nvelocity_noise_rad_s = nan", {"'plant.velocity_noise_rad_s'", "nan"}},
      {"[plant]\nnoise_seed = -1", {"'plant.noise_seed'", "-1"}},
      // [controller]: the law and its settings.
      {"[controller]\nlaw = \"pid\"", {"'controller.law'", "\"pid\"", "\"lecture\"", "\"computed_torque\""}},
      {"[controller]\nworst_case_delay_ticks = -1", {"'controller.worst_case_delay_ticks'", "-1"}},
      {"[controller]\nworst_case_delay_ticks = 51", {"'controller.worst_case_delay_ticks'", "51"}},
      {"[controller]\nallow_unstable = 1", {"'controller.allow_unstable'", "true or false", "1"}},
      {"[controller.computed_torque]\nvelocity_bandwidth_hz = [20.0, 0.0, 20.0]",
       {"'controller.computed_torque.velocity_bandwidth_hz[1]'", "0.0"}},
      {"[controller.computed_torque]\nposition_bandwidth_hz = [4.0, 4.0]",
       {"'controller.computed_torque.position_bandwidth_hz'", "4.0"}},
      {"[controller.computed_torque]\nkp = 1", {"'controller.computed_torque.kp'", "not a known setting"}},
      {"[controller]\npath_check_samples = 1", {"'controller.path_check_samples'", "1"}},
      {"[controller.reached]\nposition_tolerance_m = 0.0", {"'controller.reached.position_tolerance_m'", "0.0"}},
      {"[controller.joint_trajectory]\nacceleration = 0", {"'controller.joint_trajectory.acceleration'", "0"}},
      {"[controller]\nstatus_rate_hz = 0", {"'controller.status_rate_hz'", "0"}},
      {"[can]\nnode_ids = [1, 2, 64]", {"'can.node_ids[2]'", "64"}},
      {"[can]\nnode_ids = [1, 2, 2]", {"'can.node_ids'", "share node id 2"}},
      {"[can]\ndirections = [1, 0, 1]", {"'can.directions[1]'", "0"}},
      {"[can]\ngear_ratios = [1.0, -9.0, 1.0]", {"'can.gear_ratios[1]'", "-9"}},
      {"[can]\nprotocol = \"canopen\"", {"'can.protocol'", "\"canopen\""}},
      {"[bridge]\nencoder_timeout_ms = 0", {"'bridge.encoder_timeout_ms'", "0"}},
      {"[bridge]\nfeedback_timeout_ms = 100", {"'bridge.feedback_timeout_ms'", "100"}},
      {"[plant.can]\nencoder_rate_hz = -1", {"'plant.can.encoder_rate_hz'", "-1"}},
      {"[realtime]\nenabled = 1", {"'realtime.enabled'", "true or false", "1"}},
      {"[realtime]\nenabled = \"yes\"", {"'realtime.enabled'", "\"yes\""}},
      {"[realtime]\npriority = 0", {"'realtime.priority'", "[1, 99]", "0"}},
      {"[realtime]\npriority = 100", {"'realtime.priority'", "100"}},
      {"[realtime]\npriority = 50.5", {"'realtime.priority'", "50.5"}},
      {"[realtime]\ncpu = -2", {"'realtime.cpu'", "-2"}},
      {"[realtime]\naffinity = 1", {"'realtime.affinity'", "not a known setting"}},
      // Joint limits: min must be below max, per joint.
      {"[arm]\njoint_min_rad = [0.0, 1.0, 0.0]\njoint_max_rad = [1.0, 1.0, 1.0]",
       {"arm.joint_min_rad", "arm.joint_max_rad", "joint 2", "1.0"}},
      {"[arm]\njoint_min_rad = [0.5, -1.0, -1.0]\njoint_max_rad = [0.4, 1.0, 1.0]",
       {"arm.joint_min_rad", "arm.joint_max_rad", "joint 1", "0.5", "0.4"}},
      {"[arm]\njoint_max_rad = [3.0, 3.0, -3.5]", {"arm.joint_min_rad", "arm.joint_max_rad", "joint 3", "-3.5"}},
      // The elbow is one of three words.
      {"[controller]\nelbow = \"sideways\"", {"'controller.elbow'", "\"sideways\"", "up", "down", "nearest"}},
      {"[controller]\nelbow = \"Up\"", {"'controller.elbow'", "\"Up\""}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.text);
    const std::string message = configError(c.text);
    for (const auto& part : c.must_contain) {
      EXPECT_NE(message.find(part), std::string::npos) << "missing \"" << part << "\" in: " << message;
    }
  }
}

TEST(ConfigErrors, InvalidTomlGivesFileAndLine) {
  struct SyntaxCase {
    std::string text;
    std::string where;
  };
  for (const SyntaxCase& c : {SyntaxCase{"[loop]\nrate_hz = = 5\n", "bad.toml:2:"},
                              SyntaxCase{"[loop\nrate_hz = 5\n", "bad.toml:1:"},
                              SyntaxCase{"[loop]\nrate_hz = 1\n\nrate_hz = 2\n", "bad.toml:4:"},
                              SyntaxCase{"[arm]\nlink_lengths_m = [0.2, 0.2\n", "bad.toml:2:"}}) {
    SCOPED_TRACE(c.text);
    std::string message;
    try {
      parseConfig(c.text, "bad.toml");
      ADD_FAILURE() << "no error";
    } catch (const ConfigError& e) {
      message = e.what();
    }
    EXPECT_NE(message.find(c.where), std::string::npos) << message;
    EXPECT_NE(message.find("not valid TOML"), std::string::npos) << message;
  }
}

TEST(ConfigErrors, InvalidTomlInAFileGivesItsPathAndLine) {
  const std::string path = testing::TempDir() + "arm_runtime_tests_bad.toml";
  {
    std::ofstream out(path);
    out << "# comment\n[loop]\nrate_hz = 1000.0\n[plant\n";
  }
  try {
    loadConfigFile(path);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":4:"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

TEST(ConfigErrors, MissingFileNamesThePath) {
  const std::string path = "/nonexistent/lcm-arm/arm.toml";
  try {
    loadConfigFile(path);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(ConfigErrors, AreConfigErrorsAndRuntimeErrors) {
  EXPECT_THROW(parseConfig("[loop]\nrate_hz = 0", "x.toml"), ConfigError);
  EXPECT_THROW(parseConfig("[loop]\nrate_hz = 0", "x.toml"), std::runtime_error);
  EXPECT_THROW(loadConfigFile("/nonexistent/arm.toml"), ConfigError);
  EXPECT_THROW(parseConfig("", "x.toml", {"nonsense"}), ConfigError);
  EXPECT_THROW(parseConfig("a = ", "x.toml"), ConfigError);
}

}  // namespace
}  // namespace arm
