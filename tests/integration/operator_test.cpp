// The operator's layer end to end: the real arm-plant (lockstep), arm-controller and armctl over real LCM.
// armctl stop brakes a move and the arm holds; Ctrl-C on a waiting armctl move stops the arm, unless --detach;
// pause and resume keep to the move, and the speed override shows in the status and still reaches the target;
// armctl run runs a program, which goes on when armctl dies, and Ctrl-C on it stops the arm.
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <string>
#include <vector>

#include "arm_loop/clock.hpp"
#include "arm_system.hpp"

namespace arm::test {
namespace {

// A joint move of 5.2 rad: several seconds of simulated time, so that each command lands mid-move.
const std::vector<std::string> kFarJointsRad{"3.0", "3.0", "3.0"};

class Operator : public ::testing::Test {
 protected:
  void start(const std::string& name, int port, const std::string& config = "") {
    arm_ = std::make_unique<ArmSystem>(name, port);
    if (!config.empty()) arm_->useConfig(config);
    arm_->startPlant(/*lockstep=*/true);
    arm_->startController();
    ASSERT_TRUE(arm_->waitFor([&] { return arm_->listener().hasStatus() && arm_->listener().status().states_received > 0; }))
        << arm_->diagnostics();
  }
  std::vector<std::string> armctl(std::vector<std::string> args) const {
    args.insert(args.begin(), ARM_ARMCTL_BIN);
    for (const char* a : {"--lcm-url", "--config"}) args.emplace_back(a), args.emplace_back(a[2] == 'l' ? arm_->url() : arm_->config());
    return args;
  }
  RunResult run(const std::vector<std::string>& args, const std::string& log) const {
    return runCommand(armctl(args), std::chrono::seconds(60), arm_->dir() + "/" + log + ".log");
  }
  const arm::controller_status_t& status() const { return arm_->listener().status(); }
  double q1() const { return arm_->listener().state().position[0]; }
  // The arm has come to rest under a stop: holding, with no target.
  bool stopped() const {
    return status().mode == "holding" && status().target_type == arm::controller_status_t::TARGET_NONE;
  }
  // Past the backlog of messages that waited while the test was not reading (a child armctl ran): a status
  // stamped after now has been taken in, and then some more ticks.
  void catchUp() {
    const int64_t now = wallUtime();
    ASSERT_TRUE(arm_->waitFor([&] { return status().utime >= now; })) << arm_->diagnostics();
    ASSERT_TRUE(arm_->waitTicks(300));
  }
  // Holds its stop point: no motion over another simulated second.
  void expectStaysPut() {
    catchUp();
    const double held = q1();
    ASSERT_TRUE(arm_->waitTicks(1000));
    EXPECT_NEAR(q1(), held, 1e-3);
    EXPECT_TRUE(stopped()) << status().mode << ": " << status().message;
  }

  std::unique_ptr<ArmSystem> arm_;
};

TEST_F(Operator, ArmctlStopBrakesTheMoveAndTheArmHoldsThere) {
  start("operator-stop", 7908);
  const int64_t id = arm_->sendJointTarget({3.0, 3.0, 3.0});
  ASSERT_TRUE(arm_->waitFor([&] { return status().target_utime == id && q1() > 0.3; })) << arm_->diagnostics();
  const RunResult r = run({"stop", "--wait"}, "stop");
  EXPECT_EQ(r.exit_status, 0) << r.output << arm_->diagnostics();
  EXPECT_NE(r.output.find("stopping: braking along the path"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("holding: stopped: holding at x"), std::string::npos) << r.output;
  ASSERT_TRUE(arm_->waitFor([&] { return stopped(); }));
  EXPECT_LT(q1(), 2.9) << "the arm went on to the dropped target";
  expectStaysPut();

  // On an arm at rest, a stop is a no-op that is still answered.
  const RunResult again = run({"stop"}, "stop-again");
  EXPECT_EQ(again.exit_status, 0) << again.output;
  EXPECT_NE(again.output.find("stop: nothing is moving (mode holding)"), std::string::npos) << again.output;
}

TEST_F(Operator, CtrlCOnAWaitingMoveStopsTheArmAndDetachLeavesItGoing) {
  start("operator-ctrl-c", 7909);
  std::vector<std::string> args{"move-joints", "--rad"};
  args.insert(args.end(), kFarJointsRad.begin(), kFarJointsRad.end());
  {
    ChildProcess move(armctl(args), arm_->dir() + "/move.log");
    ASSERT_TRUE(arm_->waitFor([&] { return status().mode == "moving" && q1() > 0.3; })) << move.log();
    move.signal(SIGINT);
    const auto exit_status = move.wait(std::chrono::seconds(30));
    ASSERT_TRUE(exit_status.has_value()) << move.log();
    EXPECT_EQ(*exit_status, 1) << move.log();
    EXPECT_NE(move.log().find("interrupted: stopping the arm"), std::string::npos) << move.log();
    EXPECT_NE(move.log().find("holding: stopped"), std::string::npos) << move.log();
  }
  ASSERT_TRUE(arm_->waitFor([&] { return stopped(); })) << arm_->diagnostics();
  EXPECT_LT(q1(), 2.9) << "the arm went on to the target";
  expectStaysPut();

  // With --detach, Ctrl-C ends armctl only: the controller goes on and reaches the target.
  args.emplace_back("--detach");
  ChildProcess detached(armctl(args), arm_->dir() + "/detached.log");
  ASSERT_TRUE(arm_->waitFor([&] { return status().mode == "moving"; })) << detached.log();
  detached.signal(SIGINT);
  ASSERT_TRUE(detached.wait(std::chrono::seconds(30)).has_value());
  EXPECT_NE(detached.log().find("detached"), std::string::npos) << detached.log();
  ASSERT_TRUE(arm_->waitFor([&] { return status().mode == "holding" && status().target_type != 0; }))
      << arm_->diagnostics();
  EXPECT_NEAR(q1(), 3.0, 2e-3);
}

TEST_F(Operator, PauseResumeAndTheSpeedOverrideThroughArmctl) {
  start("operator-pause", 7910);
  const RunResult slow = run({"speed", "25"}, "speed");
  EXPECT_EQ(slow.exit_status, 0) << slow.output;
  EXPECT_NE(slow.output.find("speed override 25 %"), std::string::npos) << slow.output;
  const RunResult bad = run({"speed", "150"}, "speed-bad");
  EXPECT_EQ(bad.exit_status, 2) << bad.output;  // the command line refuses it before any message is sent
  ASSERT_TRUE(arm_->waitFor([&] { return status().speed_override == 0.25; }));

  const int64_t id = arm_->sendJointTarget({1.0, 0.0, 0.0});
  ASSERT_TRUE(arm_->waitFor([&] { return status().target_utime == id && q1() > 0.1; }));
  EXPECT_DOUBLE_EQ(status().speed_rate, 0.25);
  const RunResult pause = run({"pause"}, "pause");
  EXPECT_EQ(pause.exit_status, 0) << pause.output;
  EXPECT_NE(pause.output.find("pausing: braking along the path"), std::string::npos) << pause.output;
  ASSERT_TRUE(arm_->waitFor([&] { return status().motion_state == "paused"; })) << arm_->diagnostics();
  EXPECT_EQ(status().mode, "moving");
  const double paused_at = q1();
  ASSERT_TRUE(arm_->waitTicks(1000));
  EXPECT_NEAR(q1(), paused_at, 1e-3);
  EXPECT_LT(paused_at, 0.9);

  const RunResult resume = run({"resume"}, "resume");
  EXPECT_EQ(resume.exit_status, 0) << resume.output;
  EXPECT_NE(resume.output.find("resuming along the same path"), std::string::npos) << resume.output;
  ASSERT_TRUE(arm_->waitFor([&] { return arm_->targetSettled(id); })) << arm_->diagnostics();
  EXPECT_NEAR(q1(), 1.0, 2e-3);
  EXPECT_EQ(status().speed_override, 0.25) << "the override applies to later moves too";
}

TEST_F(Operator, ArmctlRunCompletesTheDemoProgramMoveByMove) {
  start("operator-run", 7912);
  const RunResult r = run({"run", ARM_DEMO_PROGRAM}, "run");
  EXPECT_EQ(r.exit_status, 0) << r.output << arm_->diagnostics();
  EXPECT_NE(r.output.find("accepted: program of 5 moves"), std::string::npos) << r.output;
  for (const char* move : {"move 1/5", "move 2/5", "move 3/5", "move 4/5", "move 5/5", "completed: "}) {
    EXPECT_NE(r.output.find(move), std::string::npos) << move << " in\n" << r.output;
  }
  ASSERT_TRUE(arm_->waitFor([&] { return status().mode == "holding"; }));
  EXPECT_EQ(status().target_type, arm::controller_status_t::TARGET_PROGRAM);
  EXPECT_EQ(status().program_move, 5);
  EXPECT_EQ(status().program_name, "five moves");
  catchUp();
  // Its last move: joints (30, -60, 30) degrees.
  EXPECT_NEAR(q1(), 30.0 * M_PI / 180.0, 2e-3);
  EXPECT_NEAR(arm_->listener().state().position[1], -60.0 * M_PI / 180.0, 2e-3);
}

TEST_F(Operator, ThePhysicalArmRunsTheDemoProgramAndStopsOnCtrlC) {
  start("operator-physical", 7915, ARM_PHYSICAL_CONFIG);  // the rigid body under computed torque, a tick of delay
  const RunResult r = run({"run", ARM_DEMO_PROGRAM}, "run");
  EXPECT_EQ(r.exit_status, 0) << r.output << arm_->diagnostics();
  EXPECT_NE(r.output.find("completed: "), std::string::npos) << r.output;
  catchUp();
  EXPECT_NEAR(q1(), 30.0 * M_PI / 180.0, 2e-3);

  const int64_t first = status().target_utime;
  ChildProcess again(armctl({"run", ARM_DEMO_PROGRAM}), arm_->dir() + "/again.log");
  ASSERT_TRUE(arm_->waitFor([&] {
    return status().target_utime != first && status().program_move >= 2 && status().mode == "moving";
  })) << again.log();
  again.signal(SIGINT);
  ASSERT_TRUE(again.wait(std::chrono::seconds(30)).has_value()) << again.log();
  ASSERT_TRUE(arm_->waitFor([&] { return stopped(); })) << arm_->diagnostics();
  expectStaysPut();
}

TEST_F(Operator, AProgramGoesOnWhenArmctlDiesAndANewArmctlPausesAndResumesIt) {
  start("operator-restart", 7913);
  {
    ChildProcess running(armctl({"run", ARM_DEMO_PROGRAM}), arm_->dir() + "/run.log");
    ASSERT_TRUE(arm_->waitFor([&] { return status().program_move >= 2; })) << running.log();
    running.signal(SIGKILL);  // no stop sent: the controller runs the program, not armctl
    ASSERT_TRUE(running.wait(std::chrono::seconds(10)).has_value());
  }
  const int64_t program = status().target_utime;
  const RunResult pause = run({"pause"}, "pause");
  EXPECT_EQ(pause.exit_status, 0) << pause.output;
  ASSERT_TRUE(arm_->waitFor([&] { return status().motion_state == "paused"; })) << arm_->diagnostics();
  EXPECT_EQ(status().target_utime, program);
  EXPECT_LT(status().program_move, 5);
  const RunResult resume = run({"resume"}, "resume");
  EXPECT_EQ(resume.exit_status, 0) << resume.output;
  ASSERT_TRUE(arm_->waitFor([&] { return status().mode == "holding" && status().program_move == 5; }))
      << arm_->diagnostics();
  EXPECT_EQ(status().target_utime, program) << "the same program, run to its end";
  catchUp();
  EXPECT_NEAR(q1(), 30.0 * M_PI / 180.0, 2e-3);
}

TEST_F(Operator, CtrlCOnArmctlRunStopsTheProgram) {
  start("operator-run-ctrl-c", 7914);
  ChildProcess running(armctl({"run", ARM_DEMO_PROGRAM}), arm_->dir() + "/run.log");
  ASSERT_TRUE(arm_->waitFor([&] { return status().program_move >= 2; })) << running.log();
  running.signal(SIGINT);
  const auto exit_status = running.wait(std::chrono::seconds(30));
  ASSERT_TRUE(exit_status.has_value()) << running.log();
  EXPECT_EQ(*exit_status, 1) << running.log();
  EXPECT_NE(running.log().find("interrupted: stopping the arm"), std::string::npos) << running.log();
  ASSERT_TRUE(arm_->waitFor([&] { return stopped(); })) << arm_->diagnostics();
  expectStaysPut();
}

// armctl watch --count 1 is a snapshot that scripts read: its line waits for the plant's status, even when that
// comes slower than the line's interval (here 4 Hz against 50 ms), instead of reading as if no plant ran. Then the
// lines follow at the interval.
TEST_F(Operator, ArmctlWatchFirstLineWaitsForThePlantsStatus) {
  arm_ = std::make_unique<ArmSystem>("operator-watch", 7928);
  arm_->startPlant(/*lockstep=*/true, {"--set", "plant.status_rate_hz = 4"});
  arm_->startController();
  ASSERT_TRUE(arm_->waitFor([&] { return arm_->listener().hasStatus() && arm_->listener().hasPlantStatus(); }))
      << arm_->diagnostics();
  for (int i = 0; i < 3; ++i) {
    const RunResult r = run({"watch", "--count", "1", "--interval", "0.05"}, "watch-" + std::to_string(i));
    ASSERT_EQ(r.exit_status, 0) << r.output;
    EXPECT_NE(r.output.find("state seq"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("| plant active"), std::string::npos) << r.output;
    // No bridge runs here: the line still comes, without it.
    EXPECT_EQ(r.output.find("| bridge"), std::string::npos) << r.output;
  }
  const RunResult lines = run({"watch", "--count", "3", "--interval", "0.05"}, "watch-lines");
  ASSERT_EQ(lines.exit_status, 0) << lines.output;
  size_t count = 0;
  for (size_t at = lines.output.find("state seq"); at != std::string::npos; at = lines.output.find("state seq", at + 1)) {
    ++count;
  }
  EXPECT_EQ(count, 3u) << lines.output;
  const RunResult zero = run({"watch", "--count", "1", "--interval", "0"}, "watch-zero");
  EXPECT_EQ(zero.exit_status, 2) << zero.output;
  EXPECT_NE(zero.output.find("--interval"), std::string::npos) << zero.output;
}

TEST(OperatorWithoutController, ArmctlStopSaysNobodyAnswered) {
  ArmSystem arm("operator-none", 7911);
  const RunResult r = runCommand({ARM_ARMCTL_BIN, "stop", "--timeout", "0.5", "--lcm-url", arm.url()},
                                 std::chrono::seconds(30), arm.dir() + "/stop.log");
  EXPECT_EQ(r.exit_status, 3) << r.output;
  EXPECT_NE(r.output.find("is arm-controller running"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace arm::test
