// The command lines of armctl and the processes: kinematics output, --json, and exit status 2 with
// a message naming the key or flag for every broken config or command line.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <nlohmann/json.hpp>

#include "arm_subprocess/run_command.hpp"
#include "test_directory.hpp"

namespace arm::test {
namespace {

RunResult run(const std::vector<std::string>& argv, const std::string& name) {
  return runCommand(argv, std::chrono::seconds(30), testDirectory("cli") + "/" + name + ".log");
}

nlohmann::json jsonOf(const RunResult& r) {
  // Logs go to stderr; the JSON object is the part between the outer braces.
  const auto begin = r.output.find('{');
  const auto end = r.output.rfind('}');
  return nlohmann::json::parse(r.output.substr(begin, end - begin + 1));
}

TEST(Cli, FkJsonGivesTheToolPoseAndJointPositions) {
  const RunResult r = run({ARM_ARMCTL_BIN, "fk", "--json", "0", "90", "0"}, "fk");
  ASSERT_EQ(r.exit_status, 0) << r.output;
  const auto j = jsonOf(r);
  EXPECT_NEAR(j["x"].get<double>(), 0.2, 1e-12);
  EXPECT_NEAR(j["y"].get<double>(), 0.2, 1e-12);
  EXPECT_NEAR(j["alpha"].get<double>(), M_PI / 2, 1e-12);
  ASSERT_EQ(j["joints"].size(), 3u);
  EXPECT_NEAR(j["joints"][1][0].get<double>(), 0.2, 1e-12);  // elbow at (L1, 0)
  EXPECT_NEAR(j["joints"][1][1].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(j["joints"][2][1].get<double>(), 0.2, 1e-12);  // wrist at (L1, L2)
}

TEST(Cli, IkJsonGivesBothElbowSolutionsInRadians) {
  const RunResult r = run({ARM_ARMCTL_BIN, "ik", "--json", "0.2", "0.2", "90"}, "ik");
  ASSERT_EQ(r.exit_status, 0) << r.output;
  const auto j = jsonOf(r);
  ASSERT_TRUE(j["reachable"].get<bool>());
  ASSERT_EQ(j["solutions"].size(), 2u);
  for (const auto& s : j["solutions"]) {
    const auto q = s["q"].get<std::vector<double>>();
    if (s["elbow"] == "up") {
      EXPECT_NEAR(q[0], M_PI / 2, 1e-9);
      EXPECT_NEAR(q[1], -M_PI / 2, 1e-9);
      EXPECT_NEAR(q[2], M_PI / 2, 1e-9);
    } else {
      EXPECT_EQ(s["elbow"], "down");
      EXPECT_NEAR(q[0], 0.0, 1e-9);
      EXPECT_NEAR(q[1], M_PI / 2, 1e-9);
      EXPECT_NEAR(q[2], 0.0, 1e-9);
    }
  }
}

TEST(Cli, IkOfAnUnreachablePoseSaysWhyAndExitsNonZero) {
  const RunResult r = run({ARM_ARMCTL_BIN, "ik", "--json", "--rad", "0.5", "0", "0"}, "ik-unreachable");
  EXPECT_EQ(r.exit_status, 1) << r.output;
  const auto j = jsonOf(r);
  EXPECT_FALSE(j["reachable"].get<bool>());
  EXPECT_TRUE(j["solutions"].empty());
  EXPECT_NE(j["error"].get<std::string>().find("0.5000 m"), std::string::npos) << j.dump();
}

// The physical arm's config sits beside the default one in the source tree's config/.
std::string physicalArmConfig() {
  return (std::filesystem::path(ARM_DEFAULT_CONFIG).parent_path() / "physical-arm.toml").string();
}

// A double on a command line, to the last bit.
std::string exact(double value) {
  std::ostringstream out;
  out << std::setprecision(17) << value;
  return out.str();
}

TEST(Cli, DynamicsJsonOfThePhysicalArmStretchedOut) {
  const RunResult r =
      run({ARM_ARMCTL_BIN, "--config", physicalArmConfig(), "dynamics", "--json", "0", "0", "0"}, "dynamics-physical");
  ASSERT_EQ(r.exit_status, 0) << r.output;
  const auto j = jsonOf(r);
  EXPECT_EQ(j["model"], "rigid_body");
  ASSERT_EQ(j["mass_matrix"].size(), 3u);
  // Point masses of 0.5 kg at the ends of links of (0.2, 0.2, 0.02) m: M33 = 0.5 * 0.02^2,
  // M11 = 0.5 * (0.2^2 + 0.4^2 + 0.42^2), g3 = 0.5 * 9.81 * 0.02 * cos(0).
  EXPECT_NEAR(j["mass_matrix"][2][2].get<double>(), 0.0002, 1e-15);
  EXPECT_NEAR(j["mass_matrix"][0][0].get<double>(), 0.1882, 1e-14);
  EXPECT_NEAR(j["gravity"][2].get<double>(), 0.0981, 1e-14);
  EXPECT_NEAR(j["gravity"][0].get<double>(), 9.81 * 0.5 * (0.2 + 0.4 + 0.42), 1e-13);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(j["q"][i].get<double>(), 0.0);
    EXPECT_EQ(j["coriolis"][i].get<double>(), 0.0);
    EXPECT_EQ(j["friction"][i].get<double>(), 0.0);  // at rest, even the Coulomb friction is 0
    // No torque: M a = -g. (Only joint 1 must turn downwards; the coupled outer joints may turn up relative to it.)
    double m_a = 0.0;
    for (int k = 0; k < 3; ++k) m_a += j["mass_matrix"][i][k].get<double>() * j["acceleration"][k].get<double>();
    EXPECT_NEAR(m_a, -j["gravity"][i].get<double>(), 1e-12) << "joint " << i + 1;
  }
  EXPECT_LT(j["acceleration"][0].get<double>(), 0.0);

  // The gravity torques, fed back as --torque, hold the arm still.
  const auto g = j["gravity"].get<std::vector<double>>();
  const RunResult held = run({ARM_ARMCTL_BIN, "--config", physicalArmConfig(), "dynamics", "--json", "0", "0", "0",
                              "--torque", exact(g[0]), exact(g[1]), exact(g[2])},
                             "dynamics-held");
  ASSERT_EQ(held.exit_status, 0) << held.output;
  const auto h = jsonOf(held);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(h["torque"][i].get<double>(), g[static_cast<size_t>(i)]);
    EXPECT_NEAR(h["acceleration"][i].get<double>(), 0.0, 1e-9) << "joint " << i + 1;
  }
}

TEST(Cli, DynamicsOfTheDefaultSeedModel) {
  const RunResult r = run({ARM_ARMCTL_BIN, "--config", ARM_DEFAULT_CONFIG, "dynamics", "--json", "0", "0", "0"},
                          "dynamics-seed");
  ASSERT_EQ(r.exit_status, 0) << r.output;
  const auto j = jsonOf(r);
  EXPECT_EQ(j["model"], "seed");
  // The lecture's M L per joint: lumped masses (1.5, 1.0, 0.5) kg times L = (0.2, 0.2, 0.02) m, no coupling.
  const double diagonal[] = {0.3, 0.2, 0.01};
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(j["mass_matrix"][i][k].get<double>(), i == k ? diagonal[i] : 0.0, 1e-15) << i << ", " << k;
    }
    EXPECT_EQ(j["coriolis"][i].get<double>(), 0.0);
    // Gravity M L g cos(q): the seed's acceleration under no torque is -g on every joint.
    EXPECT_NEAR(j["gravity"][i].get<double>(), diagonal[i] * 9.81, 1e-14);
    EXPECT_NEAR(j["acceleration"][i].get<double>(), -9.81, 1e-12);
  }
}

TEST(Cli, DynamicsReadsDegreesOrRadians) {
  const std::vector<std::string> degrees{ARM_ARMCTL_BIN, "--config", physicalArmConfig(), "dynamics", "--json",
                                         "30", "-45", "10", "--velocity", "10", "-20", "30", "--torque", "1", "2",
                                         "0.1"};
  const double rad = M_PI / 180.0;
  const std::vector<std::string> radians{
      ARM_ARMCTL_BIN, "--config", physicalArmConfig(), "dynamics", "--json", "--rad", exact(30 * rad),
      exact(-45 * rad), exact(10 * rad), "--velocity", exact(10 * rad), exact(-20 * rad), exact(30 * rad),
      "--torque", "1", "2", "0.1"};
  const RunResult d = run(degrees, "dynamics-degrees");
  const RunResult r = run(radians, "dynamics-radians");
  ASSERT_EQ(d.exit_status, 0) << d.output;
  ASSERT_EQ(r.exit_status, 0) << r.output;
  const auto a = jsonOf(d);
  const auto b = jsonOf(r);
  EXPECT_NEAR(a["q"][1].get<double>(), -M_PI / 4, 1e-15);
  EXPECT_NEAR(a["velocity"][2].get<double>(), M_PI / 6, 1e-15);
  EXPECT_EQ(a["torque"], b["torque"]);  // N m either way
  for (const char* key : {"q", "velocity", "coriolis", "gravity", "friction", "acceleration"}) {
    for (int i = 0; i < 3; ++i) {
      const double x = a[key][i].get<double>();
      EXPECT_NEAR(b[key][i].get<double>(), x, 1e-12 * (1.0 + std::abs(x))) << key << "[" << i << "]";
    }
  }
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(b["mass_matrix"][i][k].get<double>(), a["mass_matrix"][i][k].get<double>(), 1e-15);
    }
  }
  // The motion is real: the arm moves and every term is present.
  EXPECT_NE(a["coriolis"][0].get<double>(), 0.0);
  EXPECT_NE(a["friction"][2].get<double>(), 0.0);
}

TEST(Cli, DynamicsWantsThreeVelocities) {
  const RunResult r = run({ARM_ARMCTL_BIN, "dynamics", "0", "0", "0", "--velocity", "1", "2"}, "dynamics-two");
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_NE(r.output.find("--velocity"), std::string::npos) << r.output;
}

TEST(Cli, EveryProcessRejectsABrokenConfigWithStatus2NamingTheKey) {
  const std::string dir = testDirectory("cli-config");
  const std::string broken = dir + "/broken.toml";
  std::ofstream(broken) << "[arm]\nlink_lengths_m = [0.2, -0.2, 0.02]\n";
  const std::string unknown = dir + "/unknown.toml";
  std::ofstream(unknown) << "[plant]\ncommand_timeout = 50\n";
  for (const std::string bin : {ARM_PLANT_BIN, ARM_CONTROLLER_BIN}) {
    const RunResult negative = run({bin, "--config", broken}, "negative");
    EXPECT_EQ(negative.exit_status, 2) << negative.output;
    EXPECT_NE(negative.output.find("arm.link_lengths_m[1]"), std::string::npos) << negative.output;
    EXPECT_NE(negative.output.find("-0.2"), std::string::npos) << negative.output;

    const RunResult unknown_key = run({bin, "--config", unknown}, "unknown");
    EXPECT_EQ(unknown_key.exit_status, 2) << unknown_key.output;
    EXPECT_NE(unknown_key.output.find("plant.command_timeout"), std::string::npos) << unknown_key.output;

    const RunResult zero_rate = run({bin, "--set", "loop.rate_hz=0"}, "zero-rate");
    EXPECT_EQ(zero_rate.exit_status, 2) << zero_rate.output;
    EXPECT_NE(zero_rate.output.find("loop.rate_hz"), std::string::npos) << zero_rate.output;

    const RunResult bad_flag = run({bin, "--no-such-flag"}, "bad-flag");
    EXPECT_EQ(bad_flag.exit_status, 2) << bad_flag.output;
    EXPECT_NE(bad_flag.output.find("--no-such-flag"), std::string::npos) << bad_flag.output;

    const RunResult bad_level = run({bin, "--log-level", "loud"}, "bad-level");
    EXPECT_EQ(bad_level.exit_status, 2) << bad_level.output;
    EXPECT_NE(bad_level.output.find("--log-level"), std::string::npos) << bad_level.output;

    const RunResult missing = run({bin, "--config", dir + "/missing.toml"}, "missing");
    EXPECT_EQ(missing.exit_status, 2) << missing.output;
    EXPECT_NE(missing.output.find("--config"), std::string::npos) << missing.output;
  }
  const RunResult armctl = run({ARM_ARMCTL_BIN, "--config", broken, "fk", "0", "0", "0"}, "armctl-broken");
  EXPECT_EQ(armctl.exit_status, 2) << armctl.output;
  EXPECT_NE(armctl.output.find("arm.link_lengths_m[1]"), std::string::npos) << armctl.output;
}

TEST(Cli, ARenamedKeyWarnsOnStderrAndBothSpellingsExit2) {
  for (const std::string bin : {ARM_PLANT_BIN, ARM_CONTROLLER_BIN}) {
    // The zero rate after the renamed key ends the process before its loop, once the warning is out.
    const std::vector<std::string> old_key = {bin, "--set", "can.torque_limits_Nm=[5, 5, 5]", "--set",
                                              "bridge.status_rate_hz=0"};
    const RunResult warned = run(old_key, "renamed");
    EXPECT_EQ(warned.exit_status, 2) << warned.output;
    EXPECT_NE(warned.output.find("config key 'can.torque_limits_Nm' is deprecated: use 'can.torque_limit_Nm'"),
              std::string::npos)
        << warned.output;
    std::vector<std::string> stdout_only = {"/bin/sh", "-c", "\"$0\" \"$@\" 2>/dev/null"};
    stdout_only.insert(stdout_only.end(), old_key.begin(), old_key.end());
    const RunResult quiet = run(stdout_only, "renamed-stdout");
    EXPECT_EQ(quiet.exit_status, 2);
    EXPECT_EQ(quiet.output, "") << "the warning belongs on stderr";

    const RunResult both = run({bin, "--set", "controller.torque_max_Nm=[1, 1, 1]", "--set",
                                "controller.torque_limit_Nm=[2, 2, 2]"},
                               "renamed-both");
    EXPECT_EQ(both.exit_status, 2) << both.output;
    EXPECT_NE(both.output.find("give only 'controller.torque_limit_Nm'"), std::string::npos) << both.output;
  }
  // armctl's JSON stays clean on stdout.
  const RunResult fk = run({"/bin/sh", "-c", "\"$0\" \"$@\" 2>/dev/null", ARM_ARMCTL_BIN, "--set",
                            "controller.velocity_max_rad_s=[1, 1, 1]", "fk", "--json", "0", "0", "0"},
                           "renamed-armctl");
  EXPECT_EQ(fk.exit_status, 0) << fk.output;
  EXPECT_EQ(fk.output.find("deprecated"), std::string::npos) << fk.output;
  EXPECT_NO_THROW(jsonOf(fk));
}

TEST(Cli, HelpSaysAnglesAreDegreesUnlessRad) {
  const RunResult r = run({ARM_ARMCTL_BIN, "--help"}, "help");
  EXPECT_EQ(r.exit_status, 0);
  EXPECT_NE(r.output.find("DEGREES unless --rad"), std::string::npos) << r.output;
  for (const char* sub : {"move", "move-joints", "ik", "fk", "dynamics", "watch"}) {
    EXPECT_NE(r.output.find(sub), std::string::npos) << sub;
  }
}

}  // namespace
}  // namespace arm::test
