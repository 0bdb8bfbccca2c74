// tools/launch.sh: the dev deployment started for real on a private LCM URL and driven by the real
// armctl; Ctrl-C (SIGINT) stops every process cleanly; a process that dies stops the rest; and the
// shipped deployment files give each host its processes.
#include <gtest/gtest.h>

#include <signal.h>

#include <cerrno>
#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

#include "arm_system.hpp"
#include "arm_subprocess/child_process.hpp"
#include "arm_subprocess/run_command.hpp"
#include "test_directory.hpp"

namespace arm::test {
namespace {

std::vector<std::string> launchArgv(const std::vector<std::string>& extra) {
  std::vector<std::string> argv{ARM_LAUNCH_SH, "--bin-dir", ARM_BUILD_DIR};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return argv;
}

// The dev deployment run for real, its view on a free port rather than 8080: other tests and checkouts run beside.
std::vector<std::string> devLaunchArgv(std::vector<std::string> extra) {
  for (const char* arg : {"--arg", "view=--listen", "--arg", "view=127.0.0.1:0"}) extra.emplace_back(arg);
  return launchArgv(extra);
}

// The pid that launch.sh reports for a process ("started arm-plant (pid 123)"), or -1.
pid_t startedPid(const std::string& log, const std::string& program) {
  std::smatch m;
  const std::regex started("started " + program + R"( \(pid (\d+)\))");
  return std::regex_search(log, m, started) ? static_cast<pid_t>(std::stol(m[1])) : -1;
}

bool gone(pid_t pid) { return kill(pid, 0) != 0 && errno == ESRCH; }

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

class Launch : public ::testing::Test {
 protected:
  // A test runner started in the background may hand SIGINT down ignored, and an ignored signal
  // cannot be trapped: give launch.sh the terminal's default.
  void SetUp() override { ::signal(SIGINT, SIG_DFL); }
};

TEST_F(Launch, DevDeploymentMovesTheArmAndStopsCleanlyOnCtrlC) {
  ArmSystem probe("launch-dev", 7880);  // only listens: the processes are launch.sh's
  ChildProcess launch(devLaunchArgv({"--lcm-url", probe.url(), "--arg", "plant=--lockstep"}), probe.dir() + "/launch.log");

  const RunResult move = runCommand({ARM_ARMCTL_BIN, "move", "0.3", "0.1", "30", "--lcm-url", probe.url(), "--timeout", "60"},
                                    std::chrono::seconds(90), probe.dir() + "/move.log");
  ASSERT_EQ(move.exit_status, 0) << move.output << launch.log();
  EXPECT_TRUE(contains(move.output, "reached")) << move.output;
  ASSERT_TRUE(probe.waitFor([&] { return probe.listener().hasStatus() && probe.listener().status().mode == "holding"; }));
  const auto& pose = probe.listener().status().tool_pose;
  EXPECT_NEAR(pose[0], 0.3, 1e-3);
  EXPECT_NEAR(pose[1], 0.1, 1e-3);
  EXPECT_NEAR(pose[2], 30.0 * M_PI / 180.0, 2e-3);

  launch.signal(SIGINT);
  const auto status = launch.wait(std::chrono::seconds(30));
  const std::string log = launch.log();
  ASSERT_TRUE(status.has_value()) << log;
  EXPECT_EQ(*status, 0) << log;
  EXPECT_TRUE(contains(log, "launch     | arm-plant exited with status 0")) << log;
  EXPECT_TRUE(contains(log, "launch     | arm-controller exited with status 0")) << log;
  EXPECT_TRUE(contains(log, "launch     | arm-view exited with status 0")) << log;
  EXPECT_TRUE(contains(log, "arm-view: serving http://127.0.0.1:")) << log;
  EXPECT_TRUE(contains(log, "launch     | all stopped cleanly")) << log;
  // Every line carries the name of the process that printed it, and both processes printed.
  const std::regex prefixed(R"(^(launch|plant|controller|view) +\| .*)");
  std::istringstream lines(log);
  int plant_lines = 0, controller_lines = 0;
  for (std::string line; std::getline(lines, line);) {
    EXPECT_TRUE(std::regex_match(line, prefixed)) << line;
    plant_lines += line.rfind("plant ", 0) == 0;
    controller_lines += line.rfind("controller ", 0) == 0;
  }
  EXPECT_GT(plant_lines, 0);
  EXPECT_GT(controller_lines, 0);
  EXPECT_TRUE(contains(log, "controller | ") && contains(log, "arm-controller: stopping")) << log;
  for (const char* program : {"arm-plant", "arm-controller", "arm-view"}) {
    const pid_t pid = startedPid(log, program);
    ASSERT_GT(pid, 0) << program << "\n" << log;
    EXPECT_TRUE(gone(pid)) << program << " pid " << pid << " still exists";
  }
}

TEST_F(Launch, AProcessThatDiesStopsTheOthersAndLaunchFails) {
  ArmSystem probe("launch-dies", 7881);
  ChildProcess launch(devLaunchArgv({"--lcm-url", probe.url(), "--arg", "plant=--lockstep"}), probe.dir() + "/launch.log");
  ASSERT_TRUE(probe.waitFor([&] { return probe.listener().hasState() && probe.listener().hasStatus(); })) << launch.log();
  const pid_t controller = startedPid(launch.log(), "arm-controller");
  ASSERT_GT(controller, 0) << launch.log();
  ASSERT_EQ(kill(controller, SIGKILL), 0);

  const auto status = launch.wait(std::chrono::seconds(30));
  const std::string log = launch.log();
  ASSERT_TRUE(status.has_value()) << log;
  EXPECT_EQ(*status, 1) << log;
  EXPECT_TRUE(contains(log, "arm-controller was killed by signal 9 (SIGKILL) while running: stopping the others")) << log;
  EXPECT_TRUE(contains(log, "arm-plant exited with status 0")) << log;
  EXPECT_FALSE(contains(log, "all stopped cleanly")) << log;
  EXPECT_TRUE(gone(startedPid(log, "arm-plant")));
}

TEST_F(Launch, AProcessThatCannotStartIsReported) {
  ArmSystem probe("launch-bad-config", 7882);
  ChildProcess launch(devLaunchArgv({"--lcm-url", probe.url(), "--arg", "controller=--set", "--arg",
                                  "controller=loop.rate_hz=0"}),
                      probe.dir() + "/launch.log");
  // Only bounds a failing run: on a loaded machine starting the others and stopping them again took 35 s.
  const auto status = launch.wait(std::chrono::seconds(120));
  const std::string log = launch.log();
  ASSERT_TRUE(status.has_value()) << log;
  EXPECT_EQ(*status, 1) << log;
  EXPECT_TRUE(contains(log, "controller | arm-controller: config key 'loop.rate_hz'")) << log;
  EXPECT_TRUE(contains(log, "arm-controller exited with status 2 while running")) << log;
}

RunResult dryRun(const std::vector<std::string>& args, const std::string& name) {
  std::vector<std::string> argv = launchArgv({"--dry-run"});
  argv.insert(argv.end(), args.begin(), args.end());
  return runCommand(argv, std::chrono::seconds(30), testDirectory("launch-dry-run") + "/" + name + ".log");
}

TEST(LaunchPlan, EachHostOfTheTwoMachineExampleRunsItsOwnProcesses) {
  const std::string two = std::string(ARM_DEPLOY_DIR) + "/two-machines.toml";
  const RunResult arm_pc = dryRun({two, "--host", "arm-pc"}, "arm-pc");
  ASSERT_EQ(arm_pc.exit_status, 0) << arm_pc.output;
  EXPECT_TRUE(contains(arm_pc.output, "/arm-plant --config ")) << arm_pc.output;
  EXPECT_TRUE(contains(arm_pc.output, "--lcm-url udpm://239.255.76.67:7667\\?ttl=1")) << arm_pc.output;
  EXPECT_FALSE(contains(arm_pc.output, "arm-controller")) << arm_pc.output;

  const RunResult control_pc = dryRun({two, "--host", "control-pc"}, "control-pc");
  ASSERT_EQ(control_pc.exit_status, 0) << control_pc.output;
  EXPECT_TRUE(contains(control_pc.output, "/arm-controller --config ")) << control_pc.output;
  EXPECT_FALSE(contains(control_pc.output, "arm-plant")) << control_pc.output;

  // With the real arm the bridge takes the plant's place on the machine with the CAN interface.
  const RunResult can = dryRun({std::string(ARM_DEPLOY_DIR) + "/two-machines-can.toml", "--host", "arm-pc"}, "can");
  ASSERT_EQ(can.exit_status, 0) << can.output;
  EXPECT_TRUE(contains(can.output, "/arm-bridge --config ")) << can.output;
  EXPECT_TRUE(contains(can.output, " --can can0")) << can.output;
  EXPECT_FALSE(contains(can.output, "arm-plant")) << can.output;

  const RunResult unknown = dryRun({two, "--host", "nobody"}, "unknown");
  EXPECT_EQ(unknown.exit_status, 2);
  EXPECT_TRUE(contains(unknown.output, "no host 'nobody' (hosts: arm-pc, control-pc)")) << unknown.output;
}

TEST(LaunchPlan, WithoutAFileEveryHostRunsTheWholeSimulatedSystem) {
  const RunResult dev = dryRun({"--host", "any-name"}, "dev");
  ASSERT_EQ(dev.exit_status, 0) << dev.output;
  EXPECT_TRUE(contains(dev.output, "deploy/dev.toml: plant controller view")) << dev.output;
  EXPECT_TRUE(contains(dev.output, "/arm-view --config ")) << dev.output;
  EXPECT_TRUE(contains(dev.output, " --control")) << dev.output;
  EXPECT_TRUE(contains(dev.output, "/arm-plant --config ")) << dev.output;
  EXPECT_TRUE(contains(dev.output, "/arm-controller --config ")) << dev.output;
  EXPECT_FALSE(contains(dev.output, "--lcm-url")) << dev.output;  // LCM's default: this host only
}

TEST(LaunchPlan, EachArmOfTheFourArmDeploymentRunsWithItsPrefixAndKey) {
  const RunResult four = dryRun({std::string(ARM_DEPLOY_DIR) + "/four-arms.toml"}, "four-arms");
  ASSERT_EQ(four.exit_status, 0) << four.output;
  EXPECT_TRUE(contains(four.output, "left.plant left.controller right.plant right.controller front.plant")) << four.output;
  for (const char* arm : {"left", "right", "front", "back"}) {
    std::string prefix = arm;
    for (char& c : prefix) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    const std::regex line("/arm-plant --config \\S+ --channel-prefix " + prefix + "_ --set security.key_file\\\\ =\\\\ \\\\'\\S+/deploy/keys/" + arm + ".key\\\\'");
    EXPECT_TRUE(std::regex_search(four.output, line)) << arm << "\n" << four.output;
  }
}

TEST(LaunchPlan, ABrokenArmsTableIsNamed) {
  const std::string dir = testDirectory("launch-broken-arms");
  const std::string path = dir + "/arms.toml";
  std::ofstream(path) << "[arms.left]\nchannel_prefix = \"L_\"\n[hosts.a]\nprocesses = [\"right.plant\"]\n";
  const RunResult unknown = dryRun({path, "--host", "a"}, "unknown-arm");
  EXPECT_EQ(unknown.exit_status, 2);
  EXPECT_TRUE(contains(unknown.output, "'right.plant' names arm 'right', which has no [arms.right] table")) << unknown.output;
  std::ofstream(path) << "[arms.left]\nchannel_prefix = \"L_\"\n[arms.right]\nchannel_prefix = \"L_\"\n"
                         "[hosts.a]\nprocesses = [\"left.plant\"]\n";
  const RunResult same = dryRun({path, "--host", "a"}, "same-prefix");
  EXPECT_EQ(same.exit_status, 2);
  EXPECT_TRUE(contains(same.output, "two arms have the same channel_prefix")) << same.output;
  std::ofstream(path) << "[arms.left]\nkey = \"x\"\n[hosts.a]\nprocesses = [\"left.plant\"]\n";
  const RunResult typo = dryRun({path, "--host", "a"}, "arm-typo");
  EXPECT_EQ(typo.exit_status, 2);
  EXPECT_TRUE(contains(typo.output, "arms.left: unknown key 'key' (expected channel_prefix, key_file, accept_key_file, config)")) << typo.output;
}

TEST(LaunchPlan, ABrokenDeploymentFileIsNamedWithTheKey) {
  const std::string dir = testDirectory("launch-broken");
  const std::string path = dir + "/broken.toml";
  std::ofstream(path) << "lcm_url = \"\"\n[hosts.a]\nprocesses = [\"plant\", \"simulator\"]\n";
  const RunResult r = dryRun({path, "--host", "a"}, "broken");
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_TRUE(contains(r.output, "hosts.a.processes: unknown process 'simulator'")) << r.output;
  std::ofstream(path) << "lcm_ulr = \"\"\n[hosts.a]\nprocesses = [\"plant\"]\n";
  const RunResult typo = dryRun({path, "--host", "a"}, "typo");
  EXPECT_EQ(typo.exit_status, 2);
  EXPECT_TRUE(contains(typo.output, "unknown key 'lcm_ulr'")) << typo.output;
}

}  // namespace
}  // namespace arm::test
