// armctl identify against the real processes: arm-plant --lockstep simulates an arm whose parameters the controller
// does not know (masses up to twice the config's, off-axis centres of mass, inertias, friction and armature unlike
// config/physical-arm.toml, and two ticks of actuation delay); arm-controller starts from config/physical-arm.toml.
// armctl identify writes a config; with it the controller reaches and holds the demo's targets, its tool within
// 0.1 mm of the straight line. Exact encoders here: a 4096-count one alone puts the measured tool 0.3 mm off
// (tests/identify has quantisation and noise). Lockstep makes every run the same on a busy machine.
#include <gtest/gtest.h>

#include <arm/joint_state_t.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "arm_config/config.hpp"
#include "arm_lcm/message_conversions.hpp"
#include "arm_math/angles.hpp"
#include "arm_math/kinematics.hpp"
#include "arm_system.hpp"
#include "test_directory.hpp"

#ifndef ARM_PHYSICAL_CONFIG
#error "ARM_PHYSICAL_CONFIG must be the path of config/physical-arm.toml"
#endif

namespace arm::test {
namespace {

// The arm on the bench, which nobody told the controller about.
const std::vector<std::string> kHiddenArm{
    "--set", "dynamics.rigid_body.link_mass_kg = [1.0, 1.0, 0.3]",  // 2x, 2x and 0.6x the config's 0.5 kg
    "--set", "dynamics.rigid_body.link_com_m = [[0.11, 0.008], [0.09, -0.006], [0.012, 0.003]]",
    "--set", "dynamics.rigid_body.link_inertia_kg_m2 = [0.004, 0.002, 2e-5]",
    "--set", "dynamics.rigid_body.armature_kg_m2 = [0.001, 0.0005, 2e-5]",
    "--set", "dynamics.rigid_body.viscous_friction_Nm_s_rad = [0.05, 0.03, 0.0008]",
    "--set", "dynamics.rigid_body.coulomb_friction_Nm = [0.03, 0.02, 0.0006]",
    "--set", "plant.actuation_delay_us = 2000.0",
};

// Distance of p from the segment a-b in x-y.
double offLine(const Pose2d& p, const Pose2d& a, const Pose2d& b) {
  const Eigen::Vector2d ab(b.x - a.x, b.y - a.y), ap(p.x - a.x, p.y - a.y);
  const double t = std::clamp(ap.dot(ab) / std::max(ab.squaredNorm(), 1e-18), 0.0, 1.0);
  return (ap - t * ab).norm();
}

struct PoseMove {
  double x, y, alpha_deg;
};

struct DemoLines {
  std::vector<double> off_line_m;  // per move: the tool's largest distance from the straight line
  std::vector<double> drift_m;     // per move: from the target, over the 500 states after it is reached
  double worst() const { return *std::max_element(off_line_m.begin(), off_line_m.end()); }
};

// tools/demo.sh's pose moves from where it starts (the joints at 0), each a straight line: the tool's path, read
// from every state, against the line.
DemoLines demoLines(ArmSystem& arm, const ArmGeometry& geometry, const char* label) {
  DemoLines lines;
  const double deg = kPi / 180.0;
  EXPECT_TRUE(arm.reachedJointTarget({0.0, 0.0, 0.0})) << arm.diagnostics();
  // Every state from here on, in order: the arm holds at the start until the first target.
  LcmBus tap(arm.url());
  std::vector<Pose2d> path;
  arm::joint_state_t state;
  tap.subscribe(arm.channels().state, [&](const uint8_t* data, size_t size, int64_t) {
    if (state.decode(data, 0, static_cast<int>(size)) == static_cast<int>(size)) {
      path.push_back(forwardKinematics(geometry, toJointVector(state.position)));
    }
  }, LcmBus::Delivery::Each);
  // Each line starts where the arm holds: at the last target (it holds within microns, checked below).
  Pose2d from = forwardKinematics(geometry, JointVector::Zero());
  for (const PoseMove& m : {PoseMove{0.30, 0.10, 30}, PoseMove{0.15, 0.25, 90}, PoseMove{0.35, 0.05, 0}}) {
    const Pose2d to{m.x, m.y, m.alpha_deg * deg};
    path.clear();
    const int64_t id = arm.sendPoseTarget(to.x, to.y, to.alpha);
    EXPECT_TRUE(arm.waitFor([&] { return tap.handleWithin(0) >= 0 && arm.targetSettled(id); }, std::chrono::seconds(300)))
        << arm.diagnostics();
    EXPECT_EQ(arm.listener().status().mode, "holding") << arm.listener().status().message;
    double worst = 0.0;
    for (const Pose2d& p : path) worst = std::max(worst, offLine(p, from, to));
    // And it holds there: the next 500 states.
    const size_t reached = path.size();
    EXPECT_GT(reached, 100u);
    EXPECT_TRUE(arm.waitFor([&] { return tap.handleWithin(0) >= 0 && path.size() >= reached + 500; }));
    double drift = 0.0;
    for (size_t k = reached; k < path.size(); ++k) drift = std::max(drift, std::hypot(path[k].x - to.x, path[k].y - to.y));
    std::cout << label << ": to (" << m.x << ", " << m.y << ", " << m.alpha_deg << " deg) in " << reached << " states, "
              << worst * 1e6 << " um off the straight line; held within " << drift * 1e6 << " um of the target\n";
    lines.off_line_m.push_back(worst);
    lines.drift_m.push_back(drift);
    from = to;
  }
  return lines;
}

TEST(Identify, AnUnknownArmIsIdentifiedAndItsConfigHoldsTheDemosLines) {
  ArmSystem arm("identify", 7941);
  arm.useConfig(ARM_PHYSICAL_CONFIG);
  arm.startPlant(/*lockstep=*/true, kHiddenArm);
  // Its model's error alone reads as an external torque above config/physical-arm.toml's collision thresholds
  // at rest already: for the identification run, thresholds above that error, as docs/model.md says.
  // (ArmSystem runs a lockstep chain under normal scheduling, which leaves armctl, recording every state, a core.)
  arm.startController({"--set", "controller.reflexes.contact_threshold_Nm = [5.0, 2.5, 0.25]", "--set",
                       "controller.reflexes.collision_threshold_Nm = [6.0, 3.0, 0.3]"});
  // The config's model on this arm, for comparison.
  const DemoLines with_config = demoLines(arm, loadConfigFile(ARM_PHYSICAL_CONFIG).geometry, "config/physical-arm.toml");
  const std::string out = arm.dir() + "/identified.toml";
  const RunResult r = runCommand({ARM_ARMCTL_BIN, "identify", "--lcm-url", arm.url(), "--config", ARM_PHYSICAL_CONFIG,
                                  "--out", out, "--json", "--log", arm.dir() + "/identify.lcmlog", "--plot",
                                  arm.dir() + "/identify.png"},
                                 std::chrono::seconds(900), arm.dir() + "/identify.log");
  ASSERT_EQ(r.exit_status, 0) << r.output << arm.diagnostics();
  const size_t json_start = r.output.find("{\n");
  ASSERT_NE(json_start, std::string::npos) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output.substr(json_start, r.output.rfind("}\n") - json_start + 1));
  std::cout << "identify: condition number " << j["condition_number"] << ", validation NRMS " << j["validation_nrms"]
            << ", RMS " << j["validation_rms_Nm"] << " N m over " << j["samples"] << " ticks\n";
  for (const char* key : {"condition_number", "parameters", "validation_rms_Nm", "validation_nrms", "duration_s",
                          "samples", "validation_samples"}) {
    ASSERT_TRUE(j.contains(key)) << key;
  }
  EXPECT_GT(j["validation_samples"].get<int>(), 5000);
  EXPECT_NEAR(j["duration_s"].get<double>(), 20.0, 0.01);
  for (int i = 0; i < 3; ++i) EXPECT_LT(j["validation_nrms"][i].get<double>(), 0.03) << "joint " << i + 1;
  const SystemConfig identified = loadConfigFile(out);
  EXPECT_EQ(identified.dynamics.model, DynamicsModelKind::RigidBody);
  // What a user runs next: the controller on the identified config.
  arm.stopController(SIGTERM);
  arm.useConfig(out);
  arm.startController();

  const DemoLines with_identified = demoLines(arm, identified.geometry, "identified config");
  for (size_t k = 0; k < with_identified.off_line_m.size(); ++k) {
    SCOPED_TRACE(testing::Message() << "line " << k + 1);
    EXPECT_LT(with_identified.off_line_m[k], 1e-4);
    EXPECT_LT(with_identified.drift_m[k], 1e-3);  // within the reached tolerance, 1 mm
  }
  // Measured: 190 um with the config's model (it fails the 0.1 mm), 8 um with the identified one.
  EXPECT_LT(with_identified.worst(), 0.25 * with_config.worst()) << "identification made the difference";
}

}  // namespace
}  // namespace arm::test

namespace arm::test {
namespace {

// What armctl identify says when it cannot start or has nothing to identify from: each a reason, no config.
TEST(IdentifyRefusals, AnExcitationThatCannotBeMadeWithinTheLimits) {
  const std::string dir = testDirectory("identify-refusals");
  const RunResult r = runCommand({ARM_ARMCTL_BIN, "identify", "--config", ARM_PHYSICAL_CONFIG, "--set",
                                  "arm.joint_min_rad = [-3.14, -0.05, -3.14]", "--set",
                                  "arm.joint_max_rad = [3.14, 0.05, 3.14]", "--out", dir + "/x.toml"},
                                 std::chrono::seconds(60), dir + "/limits.log");
  EXPECT_EQ(r.exit_status, 1) << r.output;
  EXPECT_NE(r.output.find("no identification excitation fits the limits: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("joint 2's range (arm.joint_min_rad to arm.joint_max_rad) is 0.100 rad, no wider than its "
                          "margins at both ends (0.200 rad)"),
            std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/x.toml"));
}

TEST(IdentifyRefusals, ALogWithoutItsRuns) {
  const std::string dir = testDirectory("identify-refusals-log");
  { std::ofstream(dir + "/empty.lcmlog"); }
  const RunResult r = runCommand({ARM_ARMCTL_BIN, "identify", "--from-log", dir + "/empty.lcmlog", "--config",
                                  ARM_PHYSICAL_CONFIG, "--out", dir + "/x.toml"},
                                 std::chrono::seconds(60), dir + "/log.log");
  EXPECT_EQ(r.exit_status, 5) << r.output;
  EXPECT_NE(r.output.find("no identify excitation on ARM_EXCITATION (0 events read): not a log of armctl identify?"),
            std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/x.toml"));
}

}  // namespace
}  // namespace arm::test
