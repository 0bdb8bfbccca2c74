// arm-sim's scenario files: what a good one gives, and what a broken one says.
#include "scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "arm_config/config.hpp"
#include "test_directory.hpp"

namespace arm::sim {
namespace {

std::string writeScenario(const std::string& name, const std::string& text) {
  const std::string path = arm::test::testDirectory("scenario") + "/" + name + ".toml";
  std::ofstream(path) << text;
  return path;
}

std::string errorOf(const std::string& text) {
  try {
    loadScenario(writeScenario("broken", text));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, ReadsPoseAndJointMovesInDegreesWithTheirOptions) {
  const auto moves = loadScenario(writeScenario("good", R"(
[[move]]
pose = [0.3, 0.1, 30]
elbow = "down"
timeout_s = 5
[[move]]
joints = [45.0, -60.0, 30.0]
dwell_s = 0.5
[[move]]
pose = [0.45, 0.0, 0.0]
expect = "rejected"
)"));
  ASSERT_EQ(moves.size(), 3u);
  EXPECT_EQ(moves[0].kind, ScenarioMove::Kind::Pose);
  EXPECT_DOUBLE_EQ(moves[0].x_m, 0.3);
  EXPECT_DOUBLE_EQ(moves[0].alpha_rad, 30.0 * M_PI / 180.0);
  EXPECT_EQ(moves[0].elbow, 2);  // pose_target_t::ELBOW_DOWN
  EXPECT_DOUBLE_EQ(moves[0].timeout_s, 5.0);
  EXPECT_EQ(moves[1].kind, ScenarioMove::Kind::Joints);
  EXPECT_DOUBLE_EQ(moves[1].q_rad[1], -60.0 * M_PI / 180.0);
  EXPECT_DOUBLE_EQ(moves[1].dwell_s, 0.5);
  EXPECT_DOUBLE_EQ(moves[1].timeout_s, 30.0) << "the default";
  EXPECT_TRUE(moves[2].expect_rejection);
  EXPECT_FALSE(moves[0].expect_rejection);
}

TEST(Scenario, ABrokenScenarioNamesTheMoveAndTheKey) {
  EXPECT_NE(errorOf("[[move]]\npose = [0.3, 0.1]\n").find("move 1: pose must be an array of 3 numbers"), std::string::npos);
  EXPECT_NE(errorOf("[[move]]\npose = [0.3, 0.1, 0]\n[[move]]\nspeed = 2\n").find("move 2: unknown key 'speed'"),
            std::string::npos);
  EXPECT_NE(errorOf("[[move]]\npose = [0.3, 0.1, 0]\njoints = [0, 0, 0]\n").find("either pose"), std::string::npos);
  EXPECT_NE(errorOf("[[move]]\njoints = [0, 0, 0]\nelbow = \"up\"\n").find("elbow belongs to a pose move"), std::string::npos);
  EXPECT_NE(errorOf("[[move]]\npose = [0.3, 0.1, 0]\nelbow = \"left\"\n").find("elbow must be one of"), std::string::npos);
  EXPECT_NE(errorOf("[[move]]\npose = [0.3, 0.1, 0]\ntimeout_s = 0\n").find("timeout_s must be a positive"), std::string::npos);
  EXPECT_NE(errorOf("[[move]]\npose = [0.3, 0.1, 0]\ndwell_s = 1e300\n").find("at most 86400"), std::string::npos);
  EXPECT_NE(errorOf("[[move]]\npose = [0.3, 0.1, 0]\nexpect = \"maybe\"\n").find("expect must be"), std::string::npos);
  EXPECT_NE(errorOf("[[move]]\npose = [0.3, nan, 0]\n").find("finite"), std::string::npos);
  EXPECT_NE(errorOf("title = \"x\"\n").find("unknown key 'title'"), std::string::npos);
  EXPECT_NE(errorOf("").find("no [[move]]"), std::string::npos);
  EXPECT_NE(errorOf("[[move]\n").find("not a readable TOML scenario"), std::string::npos);
}

}  // namespace
}  // namespace arm::sim
