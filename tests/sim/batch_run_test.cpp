// arm-sim's batch run: the plant's and the controller's nodes on one memq:// LCM, in lockstep on a simulated
// clock. What it logs is what the processes would have sent, and the same on every run.
#include "batch_run.hpp"

#include <arm/joint_command_t.hpp>
#include <arm/joint_state_t.hpp>
#include <gtest/gtest.h>
#include <lcm/eventlog.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iterator>
#include <string>

#include "arm_lcm/channels.hpp"
#include "arm_lcm/message_checks.hpp"
#include "arm_math/kinematics.hpp"
#include "arm_subprocess/run_command.hpp"
#include "scenario.hpp"
#include "test_directory.hpp"

namespace arm::sim {
namespace {

struct LogSummary {
  int64_t states = 0, commands = 0, statuses = 0;
  bool every_command_answers_the_state_before = true;
  bool states_in_order = true;
  bool timestamps_in_order = true;
  arm::joint_state_t last_state;
};

LogSummary summarize(const std::string& path) {
  const Channels channels = Channels::withPrefix("");
  LogSummary s;
  lcm_eventlog_t* log = lcm_eventlog_create(path.c_str(), "r");
  EXPECT_NE(log, nullptr) << path;
  if (log == nullptr) return s;
  int64_t last_seq = -1, last_timestamp = 0;
  arm::joint_state_t state;
  arm::joint_command_t command;
  while (lcm_eventlog_event_t* e = lcm_eventlog_read_next_event(log)) {
    const std::string channel(e->channel, static_cast<size_t>(e->channellen));
    const auto* data = static_cast<const uint8_t*>(e->data);
    if (e->timestamp < last_timestamp) s.timestamps_in_order = false;
    last_timestamp = e->timestamp;
    if (channel == channels.state && decodeChecked(state, data, static_cast<size_t>(e->datalen))) {
      if (state.seq != last_seq + 1 && state.seq != last_seq) s.states_in_order = false;
      last_seq = state.seq;
      s.last_state = state;
      ++s.states;
    } else if (channel == channels.command && decodeChecked(command, data, static_cast<size_t>(e->datalen))) {
      if (command.state_seq != last_seq) s.every_command_answers_the_state_before = false;
      ++s.commands;
    } else if (channel == channels.controller_status) {
      ++s.statuses;
    }
    lcm_eventlog_free_event(e);
  }
  lcm_eventlog_destroy(log);
  return s;
}

std::string fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(BatchRun, TheDemosTargetsAreReachedAndEveryMessageIsLogged) {
  const std::string log = arm::test::testDirectory("batch_run") + "/demo.lcmlog";
  const BatchResult r = runBatch(SystemConfig{}, loadScenario(ARM_DEMO_SCENARIO), log);
  ASSERT_EQ(r.moves.size(), 6u);
  for (const MoveOutcome& m : r.moves) EXPECT_TRUE(m.as_expected) << m.move << ": " << m.message;
  EXPECT_TRUE(r.moves[2].rejected) << "the demo's pose beyond the reach";
  EXPECT_NE(r.moves[2].message.find("reach"), std::string::npos) << r.moves[2].message;
  EXPECT_GT(r.ticks, 5000);
  EXPECT_DOUBLE_EQ(r.simulated_s, static_cast<double>(r.ticks) * 1e-3);

  const LogSummary s = summarize(log);
  EXPECT_EQ(s.states, r.ticks) << "a tick takes in one state (the newest, sent as the run ends, stays unanswered)";
  EXPECT_EQ(s.commands, r.ticks) << "lockstep: one command answers each state";
  EXPECT_TRUE(s.every_command_answers_the_state_before);
  EXPECT_TRUE(s.states_in_order);
  EXPECT_TRUE(s.timestamps_in_order);
  EXPECT_GE(s.statuses, static_cast<int64_t>(r.simulated_s * 20)) << "the controller's status at 20 Hz of simulated time";
  // The last move's pose, held.
  const Pose2d tool = forwardKinematics(ArmGeometry{}, JointVector(s.last_state.position[0], s.last_state.position[1],
                                                                   s.last_state.position[2]));
  EXPECT_NEAR(tool.x, 0.35, 1e-3);
  EXPECT_NEAR(tool.y, 0.05, 1e-3);
  EXPECT_NEAR(tool.alpha, 0.0, 2e-3);
}

TEST(BatchRun, TwoRunsOfOneScenarioLogTheSameBytes) {
  const std::string dir = arm::test::testDirectory("batch_run_twice");
  const auto moves = loadScenario(ARM_DEMO_SCENARIO);
  runBatch(SystemConfig{}, moves, dir + "/first.lcmlog");
  runBatch(SystemConfig{}, moves, dir + "/second.lcmlog");
  const std::string first = fileBytes(dir + "/first.lcmlog");
  EXPECT_GT(first.size(), 100'000u);
  EXPECT_TRUE(first == fileBytes(dir + "/second.lcmlog")) << "a batch run depends on nothing but its inputs";
}

TEST(BatchRun, ThePhysicalArmUnderComputedTorqueReachesTheDemosTargets) {
  const std::string log = arm::test::testDirectory("batch_run_physical") + "/physical.lcmlog";
  const BatchResult r = runBatch(loadConfigFile(ARM_PHYSICAL_CONFIG), loadScenario(ARM_DEMO_SCENARIO), log);
  for (const MoveOutcome& m : r.moves) EXPECT_TRUE(m.as_expected) << m.move << ": " << m.message;
}

TEST(ArmSim, ExitsZeroWhenEveryMoveEndsAsExpectedAndItsLogIsWhatArmctlPlotDraws) {
  const std::string dir = arm::test::testDirectory("arm_sim_cli");
  const RunResult r = runCommand({ARM_SIM_BIN, ARM_DEMO_SCENARIO, "--log", dir + "/demo.lcmlog"}, std::chrono::seconds(120),
                                 dir + "/arm-sim.log");
  EXPECT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find("6/6 moves as expected"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("x real time"), std::string::npos) << r.output;
  const RunResult plot = runCommand({ARM_ARMCTL_BIN, "plot", dir + "/demo.lcmlog", "-o", dir + "/demo.png"},
                                    std::chrono::seconds(120), dir + "/plot.log");
  EXPECT_EQ(plot.exit_status, 0) << plot.output;
  // "(17497 ticks)" in arm-sim's line: one state a tick, each of them in the plot.
  const auto open = r.output.find(" simulated (");
  ASSERT_NE(open, std::string::npos) << r.output;
  const std::string ticks = r.output.substr(open + 12, r.output.find(" ticks)", open) - open - 12);
  EXPECT_NE(plot.output.find(ticks + " joint states"), std::string::npos) << ticks << " states: " << plot.output;
  EXPECT_TRUE(std::ifstream(dir + "/demo.png").good()) << plot.output;
}

TEST(ArmSim, AnUnexpectedRejectionExits1AndABrokenScenario2) {
  const std::string dir = arm::test::testDirectory("arm_sim_exits");
  std::ofstream(dir + "/far.toml") << "[[move]]\npose = [0.9, 0.0, 0.0]\n";
  RunResult r = runCommand({ARM_SIM_BIN, dir + "/far.toml", "--log", dir + "/far.lcmlog"}, std::chrono::seconds(60),
                           dir + "/far.log");
  EXPECT_EQ(r.exit_status, 1) << r.output;
  EXPECT_NE(r.output.find("rejected: out of reach"), std::string::npos) << r.output;
  std::ofstream(dir + "/broken.toml") << "[[move]]\npose = [0.3]\n";
  r = runCommand({ARM_SIM_BIN, dir + "/broken.toml"}, std::chrono::seconds(60), dir + "/broken.log");
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_NE(r.output.find("move 1: pose must be an array of 3 numbers"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace arm::sim
