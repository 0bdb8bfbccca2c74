// armctl identify against the real processes: arm-plant --lockstep simulates an arm whose parameters the controller
// does not know (masses, off-axis centres of mass, inertias, friction and armature unlike config/physical-arm.toml,
// and two ticks of actuation delay); arm-controller starts from
// config/physical-arm.toml. armctl identify writes a config; with it the controller reaches and holds the demo's
// targets, its tool within 0.1 mm of the straight line. Exact encoders here: a 4096-count one alone puts the
// measured tool 0.3 mm off (tests/identify has quantisation and noise). Lockstep makes every run the same on a busy
// machine.
#include <gtest/gtest.h>

#include <arm/joint_state_t.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "arm_config/config.hpp"
#include "arm_lcm/message_conversions.hpp"
#include "arm_math/angles.hpp"
#include "arm_math/kinematics.hpp"
#include "arm_system.hpp"

#ifndef ARM_PHYSICAL_CONFIG
#error "ARM_PHYSICAL_CONFIG must be the path of config/physical-arm.toml"
#endif

namespace arm::test {
namespace {

// The arm on the bench, which nobody told the controller about.
const std::vector<std::string> kHiddenArm{
    "--set", "dynamics.rigid_body.link_mass_kg = [0.8, 0.6, 0.3]",
    "--set", "dynamics.rigid_body.link_com_m = [[0.11, 0.008], [0.09, -0.006], [0.012, 0.003]]",
    "--set", "dynamics.rigid_body.link_inertia_kg_m2 = [0.004, 0.002, 2e-5]",
    "--set", "dynamics.rigid_body.armature_kg_m2 = [0.001, 0.0005, 2e-5]",
    "--set", "dynamics.rigid_body.viscous_friction_Nm_s_rad = [0.05, 0.03, 0.0008]",
    "--set", "dynamics.rigid_body.coulomb_friction_Nm = [0.03, 0.02, 0.0006]",
    "--set", "plant.actuation_delay_us = 2000.0",
    // A lockstep loop spins as fast as it can: under SCHED_FIFO (physical-arm.toml's realtime.mode "auto") the two
    // processes would take both cores from armctl, which records every state.
    "--realtime-mode", "off",
};
const std::vector<std::string> kNormalScheduling{"--realtime-mode", "off"};

// Distance of p from the segment a-b in x-y.
double offLine(const Pose2d& p, const Pose2d& a, const Pose2d& b) {
  const Eigen::Vector2d ab(b.x - a.x, b.y - a.y), ap(p.x - a.x, p.y - a.y);
  const double t = std::clamp(ap.dot(ab) / std::max(ab.squaredNorm(), 1e-18), 0.0, 1.0);
  return (ap - t * ab).norm();
}

struct PoseMove {
  double x, y, alpha_deg;
};

TEST(Identify, AnUnknownArmIsIdentifiedAndItsConfigHoldsTheDemosLines) {
  ArmSystem arm("identify", 7941);
  arm.useConfig(ARM_PHYSICAL_CONFIG);
  arm.startPlant(/*lockstep=*/true, kHiddenArm);
  // Its model's error alone reads as an external torque above config/physical-arm.toml's collision thresholds
  // (1.4 N m on joint 1 at rest): for the identification run, thresholds above that error, as docs/model.md says.
  arm.startController({"--realtime-mode", "off", "--set", "controller.reflexes.contact_threshold_Nm = [5.0, 2.5, 0.25]",
                       "--set", "controller.reflexes.collision_threshold_Nm = [6.0, 3.0, 0.3]"});
  const std::string out = arm.dir() + "/identified.toml";
  const std::string report = arm.dir() + "/report.json";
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
  for (int i = 0; i < 3; ++i) EXPECT_LT(j["validation_nrms"][i].get<double>(), 0.03) << "joint " << i + 1;
  const SystemConfig identified = loadConfigFile(out);
  EXPECT_EQ(identified.dynamics.model, DynamicsModelKind::RigidBody);
  // What a user runs next: the controller on the identified config.
  arm.stopController(SIGTERM);
  arm.useConfig(out);
  arm.startController(kNormalScheduling);

  const double deg = kPi / 180.0;
  ASSERT_TRUE(arm.reachedJointTarget({0.0, 0.0, 0.0})) << arm.diagnostics();  // where tools/demo.sh starts
  // Every state from here on, in order: the arm holds at the start until the first target.
  LcmBus tap(arm.url());
  std::vector<Pose2d> path;
  arm::joint_state_t state;
  tap.subscribe(arm.channels().state, [&](const uint8_t* data, size_t size, int64_t) {
    if (state.decode(data, 0, static_cast<int>(size)) == static_cast<int>(size)) {
      path.push_back(forwardKinematics(identified.geometry, toJointVector(state.position)));
    }
  }, LcmBus::Delivery::Each);
  // Each line starts where the arm holds: at the last target (it holds within microns, checked below).
  Pose2d from = forwardKinematics(identified.geometry, JointVector::Zero());
  for (const PoseMove& m : {PoseMove{0.30, 0.10, 30}, PoseMove{0.15, 0.25, 90}, PoseMove{0.35, 0.05, 0}}) {
    SCOPED_TRACE(testing::Message() << "move to (" << m.x << ", " << m.y << ", " << m.alpha_deg << ")");
    path.clear();
    const int64_t id = arm.sendPoseTarget(m.x, m.y, m.alpha_deg * deg);
    ASSERT_TRUE(arm.waitFor([&] { return tap.handleWithin(0) >= 0 && arm.targetSettled(id); }, std::chrono::seconds(300)))
        << arm.diagnostics();
    ASSERT_EQ(arm.listener().status().mode, "holding") << arm.listener().status().message;
    double worst = 0.0;
    for (const Pose2d& p : path) worst = std::max(worst, offLine(p, from, Pose2d{m.x, m.y, m.alpha_deg * deg}));
    // And it holds there: the next 500 states.
    const size_t reached = path.size();
    ASSERT_TRUE(arm.waitFor([&] { return tap.handleWithin(0) >= 0 && path.size() >= reached + 500; })) << arm.diagnostics();
    double drift = 0.0;
    for (size_t k = reached; k < path.size(); ++k) drift = std::max(drift, std::hypot(path[k].x - m.x, path[k].y - m.y));
    std::cout << "identified model: " << reached << " states, " << worst * 1e6 << " um off the straight line; held within "
              << drift * 1e6 << " um of the target\n";
    EXPECT_LT(worst, 1e-4);
    EXPECT_LT(drift, 1e-3);  // within the reached tolerance, 1 mm
    EXPECT_GT(reached, 100u);
    from = Pose2d{m.x, m.y, m.alpha_deg * deg};
  }
}

}  // namespace
}  // namespace arm::test
