// lcm-spy with our types: tools/lcm-spy.sh finds the jars and the processes' LCM URL, lcm-spy's type
// database maps every fingerprint we put on the wire to its type, and lcm-spy itself (under Xvfb) shows
// the live channels of a running arm with their decoded types instead of "??".
#include <arm/bridge_command_t.hpp>
#include <arm/bridge_status_t.hpp>
#include <arm/drive_torque_t.hpp>
#include <arm/joint_target_t.hpp>
#include <arm/pose_target_t.hpp>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include "arm_system.hpp"
#include "file_wait.hpp"
#include "virtual_display.hpp"

namespace arm::test {
namespace {

constexpr auto kCommandTimeout = std::chrono::seconds(120);

RunResult run(const std::vector<std::string>& argv, const std::string& log) {
  return runCommand(argv, kCommandTimeout, log);
}

std::string trimmed(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

// The script under test, through env so that the test sets its environment explicitly.
RunResult spyScript(const std::string& dir, const std::vector<std::string>& env, const std::vector<std::string>& args) {
  std::vector<std::string> argv{"/usr/bin/env", "-u", "LCM_DEFAULT_URL"};
  argv.insert(argv.end(), env.begin(), env.end());
  argv.emplace_back(ARM_LCM_SPY_SCRIPT);
  argv.insert(argv.end(), args.begin(), args.end());
  return run(argv, dir + "/lcm-spy-sh.log");
}

std::string spyClasspath(const std::string& dir) {
  const RunResult r = spyScript(dir, {}, {"--print-classpath"});
  EXPECT_EQ(r.exit_status, 0) << r.output;
  return trimmed(r.output);
}

// "arm.<type> <fingerprint>" for every type, from the C++ types the processes publish with.
std::string writeFingerprints(const std::string& dir) {
  const RunResult r = run({ARM_TYPE_FINGERPRINTS_BIN}, dir + "/fingerprints.txt");
  EXPECT_EQ(r.exit_status, 0) << r.output;
  return dir + "/fingerprints.txt";
}

int countLines(const std::string& text, const std::string& prefix) {
  std::istringstream lines(text);
  std::string line;
  int n = 0;
  while (std::getline(lines, line)) n += line.rfind(prefix, 0) == 0 ? 1 : 0;
  return n;
}

RunResult typeCheck(const std::string& dir, const std::string& classpath, const std::string& fingerprints) {
  return run({"/usr/bin/env", "-u", "CLASSPATH", "java", "-cp", classpath + ":" + ARM_SPY_TEST_CLASSES,
              "SpyTypeCheck", fingerprints},
             dir + "/type-check.log");
}

TEST(LcmSpy, TypeDatabaseDecodesEveryOneOfOurTypes) {
  const std::string dir = testDirectory("lcm_spy_types");
  const std::string fingerprints = writeFingerprints(dir);
  const RunResult r = typeCheck(dir, spyClasspath(dir), fingerprints);
  EXPECT_EQ(r.exit_status, 0) << r.output;
  EXPECT_EQ(countLines(r.output, "ok arm."), ARM_LCM_TYPE_COUNT) << r.output;
  for (const char* type : {"arm.joint_state_t", "arm.joint_command_t", "arm.pose_target_t", "arm.joint_target_t",
                           "arm.controller_status_t", "arm.plant_status_t", "arm.bridge_status_t",
                           "arm.bridge_command_t", "arm.drive_torque_t"}) {
    EXPECT_NE(r.output.find(std::string("ok ") + type + " "), std::string::npos) << type << "\n" << r.output;
  }
}

TEST(LcmSpy, TypeCheckFailsWhenOurJarIsMissing) {
  const std::string dir = testDirectory("lcm_spy_no_jar");
  const RunResult r = typeCheck(dir, LCM_JAR_PATH, writeFingerprints(dir));
  EXPECT_EQ(r.exit_status, 1) << r.output;
  EXPECT_EQ(countLines(r.output, "MISSING arm."), ARM_LCM_TYPE_COUNT) << r.output;
}

TEST(LcmSpy, TypeCheckFailsWhenAFingerprintDiffers) {
  const std::string dir = testDirectory("lcm_spy_changed");
  std::ifstream in(writeFingerprints(dir));
  std::ofstream out(dir + "/changed.txt");
  std::string name;
  int64_t fingerprint = 0;
  ASSERT_TRUE(in >> name >> fingerprint);
  out << name << " " << (fingerprint ^ 1) << "\n";  // what a stale jar of an older joint_state_t would hold
  out.close();
  const RunResult r = typeCheck(dir, spyClasspath(dir), dir + "/changed.txt");
  EXPECT_EQ(r.exit_status, 1) << r.output;
  EXPECT_NE(r.output.find("MISSING " + name), std::string::npos) << r.output;
}

TEST(LcmSpyLauncher, ChoosesTheLcmUrlAsTheProcessesDo) {
  const std::string dir = testDirectory("lcm_spy_url");
  const std::string file_url = "udpm://239.255.76.67:7999?ttl=1";
  const std::string config = dir + "/arm.toml";
  std::ofstream(config) << "[lcm]\nurl = \"" << file_url << "\"\n";
  const std::string env_url = "LCM_DEFAULT_URL=udpm://239.255.76.67:7998?ttl=0";
  EXPECT_EQ(trimmed(spyScript(dir, {}, {"--print-url"}).output), "");  // LCM's default
  EXPECT_EQ(trimmed(spyScript(dir, {env_url}, {"--print-url"}).output), "udpm://239.255.76.67:7998?ttl=0");
  EXPECT_EQ(trimmed(spyScript(dir, {env_url}, {"--config", config, "--print-url"}).output), file_url);
  EXPECT_EQ(trimmed(spyScript(dir, {env_url}, {"--config", config, "--lcm-url", "memq://", "--print-url"}).output),
            "memq://");
  EXPECT_EQ(trimmed(spyScript(dir, {env_url}, {"--config", ARM_DEFAULT_CONFIG, "--print-url"}).output),
            "udpm://239.255.76.67:7998?ttl=0");  // the shipped file's url "" leaves LCM_DEFAULT_URL in charge

  std::ofstream(dir + "/broken.toml") << "[lcm\n";
  const RunResult broken = spyScript(dir, {}, {"--config", dir + "/broken.toml", "--print-url"});
  EXPECT_EQ(broken.exit_status, 2);
  EXPECT_NE(broken.output.find("broken.toml"), std::string::npos) << broken.output;
}

TEST(LcmSpyLauncher, NamesTheMissingPackage) {
  const std::string dir = testDirectory("lcm_spy_missing");
  const RunResult no_lcm = spyScript(dir, {"LCM_JAR=/nonexistent/lcm.jar"}, {"--dry-run"});
  EXPECT_EQ(no_lcm.exit_status, 1);
  EXPECT_NE(no_lcm.output.find("liblcm-java"), std::string::npos) << no_lcm.output;
  const RunResult no_chart = spyScript(dir, {"JCHART2D_JAR=/nonexistent/jchart2d.jar"}, {"--dry-run"});
  EXPECT_EQ(no_chart.exit_status, 1);
  EXPECT_NE(no_chart.output.find("jchart2d"), std::string::npos) << no_chart.output;
  const RunResult no_types = spyScript(dir, {"ARM_TYPES_JAR=/nonexistent/arm_lcmtypes.jar"}, {"--dry-run"});
  EXPECT_EQ(no_types.exit_status, 1);
  EXPECT_NE(no_types.output.find("arm_lcmtypes.jar"), std::string::npos) << no_types.output;
}

// The arm in lockstep, plus the two bridge channels and the two target channels, which nothing
// publishes on its own here: every one of our channels is live.
class LiveArm {
 public:
  explicit LiveArm(int port) : system_("lcm_spy_live", port) {}
  void start() {
    system_.startPlant(true);
    system_.startController();
  }
  ArmSystem& system() { return system_; }

  void publishTheOthers() {
    const Channels& c = system_.channels();
    arm::pose_target_t pose{};
    pose.x = 0.3;
    pose.y = 0.1;
    system_.publishRaw(c.pose_target, encode(pose));
    arm::joint_target_t joints{};
    joints.num_joints = 3;
    joints.position = {0.3, -0.5, 0.2};
    system_.publishRaw(c.joint_target, encode(joints));
    system_.publishRaw(c.bridge_status, encode(arm::bridge_status_t{}));
    system_.publishRaw(c.bridge_command, encode(arm::bridge_command_t{}));
    system_.publishRaw(c.drive_torque, encode(arm::drive_torque_t{}));
  }

 private:
  template <class Message>
  static std::vector<uint8_t> encode(const Message& m) {
    std::vector<uint8_t> bytes(static_cast<size_t>(m.getEncodedSize()));
    m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    return bytes;
  }
  ArmSystem system_;
};

TEST(LcmSpy, ShowsEveryLiveChannelWithItsDecodedType) {
  LiveArm arm(7870);
  VirtualDisplay display(arm.system().dir());
  const Channels& c = arm.system().channels();
  ChildProcess probe({"/usr/bin/env", "-u", "CLASSPATH", "DISPLAY=" + display.display(), "java",
                      "-Djava.net.preferIPv4Stack=true", "-cp",
                      spyClasspath(arm.system().dir()) + ":" + ARM_SPY_TEST_CLASSES, "SpyProbe", arm.system().url(),
                      "90", c.state, c.command, c.controller_status, c.plant_status, c.pose_target, c.joint_target,
                      c.bridge_status, c.bridge_command, c.drive_torque},
                     arm.system().dir() + "/spy-probe.log");
  // Once lcm-spy listens, one message on each of the other channels is enough. They go first, while the
  // network is quiet: the lockstep arm, started after them, sends as fast as it can and may fill the socket
  // buffer of a JVM that takes its messages in more slowly, and then the kernel drops what comes. The arm's
  // own channels keep coming, so a drop among them does not matter.
  ASSERT_TRUE(waitForLogText(probe, arm.system().dir() + "/spy-probe.log", "listening", std::chrono::seconds(90)))
      << probe.log();
  arm.publishTheOthers();
  arm.start();
  const std::optional<int> status = probe.wait(std::chrono::seconds(120));
  ASSERT_TRUE(status.has_value()) << probe.log();
  EXPECT_EQ(*status, 0) << probe.log() << arm.system().diagnostics();
  const std::string seen = probe.log();
  for (const auto& [channel, type] : std::vector<std::pair<std::string, std::string>>{
           {c.state, "arm.joint_state_t"}, {c.command, "arm.joint_command_t"},
           {c.controller_status, "arm.controller_status_t"}, {c.plant_status, "arm.plant_status_t"},
           {c.pose_target, "arm.pose_target_t"}, {c.joint_target, "arm.joint_target_t"},
           {c.bridge_status, "arm.bridge_status_t"}, {c.bridge_command, "arm.bridge_command_t"},
           {c.drive_torque, "arm.drive_torque_t"}}) {
    EXPECT_NE(seen.find(channel + " " + type + " "), std::string::npos) << channel << "\n" << seen;
  }
  // Every channel is decoded, but LCM's own: each process started after lcm-spy sends LCM_SELF_TEST.
  std::istringstream lines(seen);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("LCM_SELF_TEST ", 0) == 0) continue;
    EXPECT_EQ(line.find(" ?? "), std::string::npos) << seen;
  }
}

TEST(LcmSpyLauncher, StartsLcmSpyAndStaysUpWhileTheArmRuns) {
  ArmSystem arm("lcm_spy_launcher", 7871);
  arm.startPlant(true);
  arm.startController();
  VirtualDisplay display(arm.dir());
  ChildProcess spy({"/usr/bin/env", "DISPLAY=" + display.display(), ARM_LCM_SPY_SCRIPT, "--lcm-url", arm.url()},
                   arm.dir() + "/lcm-spy.log");
  // lcm-spy prints how many types its database found once its window is up.
  const std::string found_types = "Found " + std::to_string(ARM_LCM_TYPE_COUNT) + " LCM types";
  ASSERT_TRUE(waitForLogText(spy, arm.dir() + "/lcm-spy.log", found_types, std::chrono::seconds(90))) << spy.log();
  ASSERT_TRUE(spy.running()) << spy.log();
  ASSERT_TRUE(arm.waitTicks(2000));  // traffic for it to take in
  EXPECT_TRUE(spy.running()) << spy.log();
  EXPECT_EQ(spy.log().find("Exception"), std::string::npos) << spy.log();
}

}  // namespace
}  // namespace arm::test
