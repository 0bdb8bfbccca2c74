// arm_config: --set overrides over the shipped files and over text, merged, in order, and checked.
#include "arm_config/config.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "arm_config/common_options.hpp"
#include "config_test_support.hpp"

namespace arm {
namespace {

// --channel-prefix is checked as the config key is: a line end in it would bend every channel's name.
TEST(ConfigOverrides, AChannelPrefixFlagWithAControlCharacterIsRefusedNamingTheFlag) {
  CommonOptions options;
  options.channel_prefix = std::string("A\rB_");
  try {
    resolveConfig(options);
    FAIL() << "a prefix with a carriage return was taken";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("--channel-prefix"), std::string::npos) << what;
    EXPECT_NE(what.find("0x0d at byte 1"), std::string::npos) << what;
  }
  options.channel_prefix = std::string("lab.arm1.");
  EXPECT_EQ(resolveConfig(options).lcm.channel_prefix, "lab.arm1.");
}

// The real-time flags: --realtime-mode, then --realtime over it; --cpu is this process's CPU, over the file's
// CPU for each process.
TEST(ConfigOverrides, RealTimeFlagsOverTheFile) {
  CommonOptions options;
  options.overrides = {"realtime.plant_cpu = 1", "realtime.controller_cpu = 0"};
  EXPECT_EQ(resolveConfig(options).realtime.mode, RealtimeMode::Off);
  EXPECT_EQ(resolveConfig(options).realtime.forProcess("arm-plant").cpu, 1);
  options.realtime_mode = "auto";
  EXPECT_EQ(resolveConfig(options).realtime.mode, RealtimeMode::Auto);
  options.realtime = true;
  EXPECT_EQ(resolveConfig(options).realtime.mode, RealtimeMode::On);
  options.cpu = 0;
  EXPECT_EQ(resolveConfig(options).realtime.forProcess("arm-plant").cpu, 0);
  EXPECT_EQ(resolveConfig(options).realtime.forProcess("arm-controller").cpu, 0);
}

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

}  // namespace
}  // namespace arm
