// arm_config errors: each names the full dotted key and the bad value; invalid TOML gives the file and
// the line; a missing file names its path.
#include "arm_config/config.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "config_test_support.hpp"

namespace arm {
namespace {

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
      {"[lcm]\nchannel_prefix = \"LEFT\\n\"", {"'lcm.channel_prefix'", "0x0a at byte 4", "printable"}},
      {"[lcm]\nchannel_prefix = \"A\\u0000B_\"", {"'lcm.channel_prefix'", "0x00 at byte 1"}},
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
      {"[dynamics.rigid_body]\nlink_com_m = [0.2, [0.2, 0.3], 0.02]",
       {"'dynamics.rigid_body.link_com_m[1][1]'", "0.3", "off its axis"}},
      {"[dynamics.rigid_body]\nlink_com_m = [0.2, [0.2], 0.02]",
       {"'dynamics.rigid_body.link_com_m[1]'", "a number x or a pair [x, y]"}},
      {"[dynamics.rigid_body]\nlink_com_m = [0.2, [0.2, nan], 0.02]", {"'dynamics.rigid_body.link_com_m[1][1]'", "nan"}},
      {"[dynamics.rigid_body]\nlink_com_m = [0.2, 0.2]", {"'dynamics.rigid_body.link_com_m'", "an array of 3 entries"}},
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
      {"[plant.can]\ntorques_msg_rate_ms = -10", {"'plant.can.torques_msg_rate_ms'", "-10"}},
      {"[plant.can]\ntorques_msg_rate_ms = 86400000", {"'plant.can.torques_msg_rate_ms'", "86400000"}},
      {"[plant.can]\ntorques_msg_rate_ms = 2.5", {"'plant.can.torques_msg_rate_ms'", "2.5"}},
      {"[plant.can]\nvel_limit_share = 0.0", {"'plant.can.vel_limit_share'"}},
      {"[plant.can]\nvel_limit_tolerance = 0.5", {"'plant.can.vel_limit_tolerance'", "expected 0 (off) or at least 1"}},
      {"[plant.can]\nvel_limit_share = 0.8", {"'plant.can.vel_limit_share' x 'plant.can.vel_limit_tolerance'", "0.96"}},
      {"[realtime]\nenabled = 1", {"'realtime.enabled'", "true or false", "1"}},
      {"[realtime]\nenabled = \"yes\"", {"'realtime.enabled'", "\"yes\""}},
      {"[realtime]\nmode = \"fast\"", {"'realtime.mode'", "one of \"auto\" \"on\" \"off\"", "\"fast\""}},
      {"[realtime]\nmode = true", {"'realtime.mode'", "one of", "true"}},
      {"[realtime]\npriority = 0", {"'realtime.priority'", "[1, 99]", "0"}},
      {"[realtime]\npriority = 100", {"'realtime.priority'", "100"}},
      {"[realtime]\npriority = 50.5", {"'realtime.priority'", "50.5"}},
      {"[realtime]\ncpu = -2", {"'realtime.cpu'", "-2"}},
      {"[realtime]\ncontroller_cpu = -3", {"'realtime.controller_cpu'", "-3"}},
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
      // MIT mode: a model that is no preset, a reply id that is a motor's, a joint that maps past the drive's range.
      {"[can]\nprotocol = \"mit\"\n[can.mit]\nmodels = [\"AK80-9\", \"AK99\", \"custom\"]",
       {"'can.mit.models[1]'", "\"AK99\"", "\"AK60-6\"", "\"custom\""}},
      {"[can]\nprotocol = \"mit\"\nnode_ids = [0, 1, 2]", {"'can.node_ids'", "joint 1", "can.mit.master_id"}},
      {"[can]\nprotocol = \"mit\"\ngear_ratios = [1.0, 5.0, 1.0]", {"joint 2", "15.7", "12.5", "wrap"}},
      {"[plant.can]\nmit_reply_dlc = 7", {"'plant.can.mit_reply_dlc'", "7", "6 or 8"}},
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
