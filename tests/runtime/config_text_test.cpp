// arm_config from TOML text: each key changes only its own field, integers where floats are expected,
// empty tables, and the inertia a rigid body joint needs.
#include "arm_config/config.hpp"

#include <gtest/gtest.h>

#include <array>
#include <set>
#include <string>
#include <vector>

#include "config_test_support.hpp"

namespace arm {
namespace {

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
      // A centre of mass off the link's axis is a pair [along, across]; a number alone means on the axis.
      {"[dynamics.rigid_body]\nlink_com_m = [0.2, [0.2, -0.01], 0.02]", {"dynamics.rigid_body.links[1].com_y_m"}},
      {"[dynamics.rigid_body]\nlink_com_m = [[0.15, 0.0], 0.2, 0.02]", {"dynamics.rigid_body.links[0].com_m"}},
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
      {"[realtime]\nmode = \"auto\"", {"realtime.mode"}},
      {"[realtime]\nmode = \"on\"", {"realtime.mode"}},
      {"[realtime]\nmode = \"off\"", {}},
      {"[realtime]\nenabled = true", {"realtime.mode"}},
      {"[realtime]\npriority = 40", {"realtime.priority"}},
      {"[realtime]\ncpu = 1", {"realtime.cpu"}},
      {"[realtime]\nplant_cpu = 0", {"realtime.plant_cpu"}},
      {"[realtime]\ncontroller_cpu = 1", {"realtime.controller_cpu"}},
      {"[realtime]\nbridge_cpu = 0", {"realtime.bridge_cpu"}},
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

}  // namespace
}  // namespace arm
