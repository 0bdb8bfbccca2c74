// Who may move the arm: the real processes with a key ([security]), an attacker process on the same LCM network
// with no key or a wrong one, replays of captured messages on the arm's own channels and on another arm's, a key
// rotated during a move, and four arms with their own prefixes and keys moving at once, all in lockstep.
#include <gtest/gtest.h>
#include <signal.h>
#include <sodium.h>
#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <arm/joint_target_t.hpp>
#include <arm/motion_command_t.hpp>

#include "arm_loop/clock.hpp"
#include "arm_signing/message_auth.hpp"
#include "arm_system.hpp"
#include "test_directory.hpp"

namespace arm::test::authentication_test {
namespace {

// Ports 7916 to 7919 are this file's.
constexpr int kAttackPort = 7916;
constexpr int kRotationPort = 7917;
constexpr int kFourArmsPort = 7918;
constexpr int kStartPort = 7919;

// A random key, written whole (a temporary file renamed over the old one), so a reader never sees half of it.
void writeKey(const std::string& path, mode_t mode = 0600) {
  if (sodium_init() < 0) FAIL() << "libsodium";
  AuthKey key{};
  randombytes_buf(key.data(), key.size());
  const std::string partial = path + ".partial";
  std::ofstream(partial, std::ios::binary).write(reinterpret_cast<const char*>(key.data()), key.size());
  chmod(partial.c_str(), mode);
  std::filesystem::rename(partial, path);
}

void copyKey(const std::string& from, const std::string& to) {
  const std::string partial = to + ".partial";
  std::filesystem::copy_file(from, partial, std::filesystem::copy_options::overwrite_existing);
  chmod(partial.c_str(), 0600);
  std::filesystem::rename(partial, to);
}

bool near(const std::vector<double>& a, const std::vector<double>& b, double tolerance) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (std::abs(a[i] - b[i]) > tolerance) return false;
  }
  return true;
}

std::unique_ptr<ChildProcess> startAttacker(const ArmSystem& arm, const std::string& name,
                                            const std::vector<std::string>& args) {
  std::vector<std::string> argv{ARM_BUS_ATTACKER_BIN, "--lcm-url", arm.url(), "--duration", "600"};
  argv.insert(argv.end(), args.begin(), args.end());
  return std::make_unique<ChildProcess>(argv, arm.dir() + "/" + name + ".log");
}

TEST(Authentication, AnAttackerWithoutTheKeyCannotMoveTheArmAndEveryReasonIsCounted) {
  const std::string dir = testDirectory("auth_attack_keys");
  const std::string key = dir + "/arm.key";
  const std::string wrong = dir + "/wrong.key";
  writeKey(key);
  writeKey(wrong);
  // Two arms on one network, with the same key: the channel name under the MAC still keeps them apart.
  ArmSystem arm("auth_attack", kAttackPort);
  ArmSystem other("auth_attack_left", kAttackPort, "LEFT_");
  // A window of 1 s, so that the log captured below is out of it by the time it is replayed.
  const std::vector<std::string> window{"--set", "security.max_clock_offset_s = 1.0"};
  for (ArmSystem* a : {&arm, &other}) {
    a->useKey(key);
    a->startPlant(true, window);
    a->startController(window);
  }
  ASSERT_TRUE(arm.waitTicks(10)) << arm.diagnostics();
  ASSERT_TRUE(other.waitTicks(10)) << other.diagnostics();

  // Captured with lcm-logger during a genuine move.
  const std::string capture = arm.dir() + "/capture.lcmlog";
  auto logger = std::make_unique<ChildProcess>(
      std::vector<std::string>{"/usr/bin/env", "lcm-logger", "--lcm-url=" + arm.url(), "--quiet", "--force", capture},
      arm.dir() + "/logger.log");
  const std::vector<double> first{0.4, -0.5, 0.3};
  ASSERT_TRUE(arm.reachedJointTarget(first)) << arm.diagnostics();
  logger->signal(SIGINT);
  logger->wait(std::chrono::seconds(10));
  ASSERT_GT(std::filesystem::file_size(capture), 1000u);
  // The captured processes stop and new ones start: to them the capture's senders are strangers, and by the time
  // it is replayed, older than the window.
  const int64_t old_seq = arm.listener().state().seq;
  arm.plant().stop();
  arm.controller().stop();
  arm.startPlant(true, window);
  arm.startController(window);
  ASSERT_TRUE(arm.waitFor([&] { return arm.listener().state().seq < old_seq; })) << arm.diagnostics();
  ASSERT_TRUE(arm.waitTicks(10)) << arm.diagnostics();
  ASSERT_TRUE(other.waitFor([&] { return other.listener().hasStatus(); })) << other.diagnostics();
  const std::vector<double> other_before = other.listener().state().position;

  auto no_key = startAttacker(arm, "attacker_no_key", {"--forge", "--replay-live", "--replay-log", capture,
                                                        "--onto-prefix", "LEFT_"});
  auto wrong_key = startAttacker(arm, "attacker_wrong_key", {"--forge", "--key", wrong});
  const auto counts = [&](const auto& s) {
    return s.auth_rejected_unsigned > 0 && s.auth_rejected_bad_mac > 0 && s.auth_rejected_replay > 0;
  };
  ASSERT_TRUE(arm.waitFor([&] { return arm.listener().hasStatus() && counts(arm.listener().status()); }))
      << "the attack never reached the controller\n" << no_key->log() << wrong_key->log() << arm.diagnostics();

  const std::vector<double> second{-0.3, 0.6, -0.2};
  ASSERT_TRUE(arm.reachedJointTarget(second)) << arm.diagnostics() << no_key->log() << wrong_key->log();
  ASSERT_TRUE(arm.waitTicks(500));  // held there under the attack
  ASSERT_TRUE(arm.waitFor([&] {
    return counts(arm.listener().status()) && arm.listener().status().auth_rejected_window > 0 &&
           arm.listener().hasPlantStatus() && counts(arm.listener().plantStatus());
  })) << arm.diagnostics();
  ASSERT_TRUE(other.waitFor([&] {
    return other.listener().hasPlantStatus() && other.listener().plantStatus().auth_rejected_bad_mac > 0 &&
           other.listener().status().auth_rejected_bad_mac > 0;
  })) << "the replays onto the other arm's channels were not seen there\n" << other.diagnostics();

  const arm::controller_status_t s = arm.listener().status();
  EXPECT_EQ(s.mode, "holding");
  EXPECT_TRUE(near(arm.listener().state().position, second, 2e-3)) << arm.diagnostics();
  EXPECT_EQ(s.auth, "authenticated");
  EXPECT_EQ(s.targets_accepted, 1) << "a forged or replayed target was taken";
  EXPECT_EQ(s.targets_rejected, 0);
  EXPECT_EQ(s.dropped_undecodable + s.dropped_wrong_size + s.dropped_non_finite + s.dropped_out_of_range, 0)
      << "forgeries reached the message checks: the bus should have dropped them before";
  EXPECT_EQ(s.states_lost, 0) << "a forged state's seq was taken";
  const arm::plant_status_t p = arm.listener().plantStatus();
  EXPECT_EQ(p.command_conflicts, 0) << "a forged command looked like a second controller: it was taken in";
  EXPECT_EQ(p.commands_stale + p.dropped_undecodable + p.dropped_out_of_range + p.dropped_not_increasing, 0);
  EXPECT_EQ(p.command_link, "active");

  const arm::controller_status_t o = other.listener().status();
  EXPECT_EQ(o.targets_accepted, 0) << "a target replayed from the first arm moved the other";
  EXPECT_TRUE(near(other.listener().state().position, other_before, 1e-3)) << "the other arm moved";
  EXPECT_NE(o.mode, "moving");
  EXPECT_EQ(other.listener().plantStatus().command_conflicts, 0);

  // The first rejection of each reason is in the log, and not every one (rate-limited).
  const std::string log = arm.controller().log();
  for (const char* reason : {": unsigned;", ": bad MAC", ": replay", ": counter outside the clock window"}) {
    std::istringstream lines(log);
    bool logged = false;
    for (std::string line; std::getline(lines, line);) {
      logged = logged || (line.find("security: rejected a message on ARM_") != std::string::npos &&
                          line.find(reason) != std::string::npos);
    }
    EXPECT_TRUE(logged) << reason << "\n" << log;
  }
  EXPECT_LT(std::count(log.begin(), log.end(), '\n'), 400) << "rejections are logged at most once a second each";
}

TEST(Authentication, ARotatedKeyKeepsTheArmMoving) {
  const std::string dir = testDirectory("auth_rotation_keys");
  const std::string key = dir + "/arm.key";
  const std::string accept = dir + "/accept.key";
  const std::string old_key = dir + "/old.key";
  const std::string new_key = dir + "/new.key";
  writeKey(old_key);
  writeKey(new_key);
  copyKey(old_key, key);
  ArmSystem arm("auth_rotation", kRotationPort);
  arm.useKey(key, accept);  // no second key yet: the file is absent
  // In real time, and slowly, so that the move lasts the seconds a rotation takes (files are read once a second).
  arm.startPlant(false, ArmSystem::patientPeers());
  std::vector<std::string> slow = ArmSystem::patientPeers();
  slow.insert(slow.end(), {"--set", "controller.joint_trajectory.max_velocity = 0.2"});
  arm.startController(slow);
  ASSERT_TRUE(arm.waitTicks(10)) << arm.diagnostics();
  const std::string old_id = keyId(readKeyFile(old_key));
  const std::string new_id = keyId(readKeyFile(new_key));

  const auto keys_are = [&](const std::string& signing, const std::string& accepted) {
    return arm.waitFor([&] {
      const auto& s = arm.listener().status();
      const auto& p = arm.listener().plantStatus();
      return arm.listener().hasPlantStatus() && s.auth_key_id == signing && s.auth_accept_key_id == accepted &&
             p.auth_key_id == signing && p.auth_accept_key_id == accepted;
    });
  };
  ASSERT_TRUE(keys_are(old_id, "")) << arm.diagnostics();
  const int64_t target = arm.sendJointTarget({1.2, -0.9, 0.6});  // 8 s at 0.2 rad/s
  // What a rotation could break: a peer's key refused. (A process starved for seconds by a loaded machine also
  // refuses its backlog as outside the window: stale, and no matter of keys.)
  const auto rejections = [&] {
    const auto& s = arm.listener().status();
    const auto& p = arm.listener().plantStatus();
    return s.auth_rejected_bad_mac + s.auth_rejected_unsigned + s.auth_rejected_replay + p.auth_rejected_bad_mac +
           p.auth_rejected_unsigned + p.auth_rejected_replay;
  };
  ASSERT_TRUE(arm.waitFor([&] { return arm.listener().status().mode == "moving"; }));

  // Step 1: every process accepts the new key. Step 2: they sign with it and still accept the old one.
  copyKey(new_key, accept);
  ASSERT_TRUE(keys_are(old_id, new_id)) << arm.diagnostics();
  copyKey(new_key, key);
  copyKey(old_key, accept);
  ASSERT_TRUE(keys_are(new_id, old_id)) << arm.diagnostics();
  EXPECT_EQ(arm.listener().status().mode, "moving") << "the rotation outlasted the move: make the move longer";
  EXPECT_EQ(rejections(), 0) << "a process refused its peer's key during the rotation\n" << arm.diagnostics();
  ASSERT_TRUE(arm.waitFor([&] { return arm.targetSettled(target); })) << arm.diagnostics();
  EXPECT_EQ(arm.listener().status().mode, "holding");
  EXPECT_EQ(arm.listener().status().target_utime, target);

  // Step 3: the old key is taken away (an empty file); a target signed with it no longer moves the arm.
  std::ofstream(accept, std::ios::trunc).close();
  ASSERT_TRUE(keys_are(new_id, "")) << arm.diagnostics();
  const arm::controller_status_t before = arm.listener().status();
  EXPECT_EQ(before.state_timeouts, 0) << "the states stopped during the rotation";
  EXPECT_EQ(arm.listener().plantStatus().command_timeouts, 0) << "the commands stopped during the rotation";
  EXPECT_GE(before.auth_key_reloads, 3);
  EXPECT_EQ(before.auth_key_error, "");

  // The old key stays accepted for a grace period after that reload. A stale operator's speed override of 100 %
  // (harmless while it is still taken) is sent until the controller refuses it as a bad MAC.
  ArmSystem stale("auth_rotation_stale_operator", kRotationPort);
  stale.useKey(old_key);
  arm::motion_command_t full_speed{};
  full_speed.action = arm::motion_command_t::SET_SPEED;
  full_speed.speed = 1.0;
  int64_t last_sent = 0;
  ASSERT_TRUE(arm.waitFor([&] {
    if (arm.listener().status().auth_rejected_bad_mac > before.auth_rejected_bad_mac) return true;
    if (monotonicNs() - last_sent > 200'000'000) {  // a new command each time: a new counter, not a repeat
      full_speed.utime = wallUtime();
      std::vector<uint8_t> bytes(static_cast<size_t>(full_speed.getEncodedSize()));
      full_speed.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
      stale.publishRaw(arm.channels().motion, bytes);  // signed with the old key by stale's bus
      last_sent = monotonicNs();
    }
    return false;
  })) << arm.diagnostics();
  EXPECT_EQ(arm.listener().status().target_utime, target);
  EXPECT_EQ(arm.listener().status().mode, "holding");
  EXPECT_TRUE(arm.reachedJointTarget({0.2, 0.2, 0.2})) << arm.diagnostics();
}

TEST(Authentication, FourArmsWithTheirOwnPrefixesAndKeysEachReachTheirOwnTarget) {
  const std::string dir = testDirectory("auth_four_arms_keys");
  const std::vector<std::string> prefixes{"A_", "B_", "C_", "D_"};
  const std::vector<std::vector<double>> targets{{0.5, -0.4, 0.2}, {-0.5, 0.4, -0.2}, {0.9, -1.2, 0.4}, {0.1, 0.7, -0.6}};
  std::vector<std::unique_ptr<ArmSystem>> arms;
  for (size_t i = 0; i < prefixes.size(); ++i) {
    const std::string key = dir + "/" + prefixes[i] + ".key";
    writeKey(key);
    arms.push_back(std::make_unique<ArmSystem>("auth_four_arms_" + prefixes[i], kFourArmsPort, prefixes[i]));
    arms.back()->useKey(key);
    arms.back()->startPlant(true);
    arms.back()->startController();
  }
  for (auto& a : arms) ASSERT_TRUE(a->waitTicks(10)) << a->diagnostics();
  std::vector<int64_t> ids;
  for (size_t i = 0; i < arms.size(); ++i) ids.push_back(arms[i]->sendJointTarget(targets[i]));
  for (size_t i = 0; i < arms.size(); ++i) {
    ArmSystem& a = *arms[i];
    ASSERT_TRUE(a.waitFor([&] { return a.targetSettled(ids[i]); })) << a.diagnostics();
    EXPECT_EQ(a.listener().status().mode, "holding") << prefixes[i];
    EXPECT_TRUE(near(a.listener().state().position, targets[i], 2e-3)) << prefixes[i];
    EXPECT_EQ(a.listener().status().targets_accepted, 1) << prefixes[i] << ": another arm's target was taken";
    EXPECT_EQ(a.listener().plantStatus().command_conflicts, 0) << prefixes[i];
    // Each arm hears only its own channels: nothing of the others reaches it, so nothing is rejected either.
    EXPECT_EQ(a.listener().status().auth_rejected_bad_mac, 0) << prefixes[i];
  }

  // armctl --arm picks one arm of a deployment file: its prefix and its key, and the deployment's URL.
  const std::string deployment = dir + "/arms.toml";
  std::ofstream file(deployment);
  file << "lcm_url = \"" << arms[0]->url() << "\"\n";
  for (size_t i = 0; i < prefixes.size(); ++i) {
    file << "[arms.arm" << i << "]\nchannel_prefix = \"" << prefixes[i] << "\"\nkey_file = \"" << prefixes[i]
         << ".key\"\n";  // relative to the deployment file
  }
  file << "[hosts.\"*\"]\nprocesses = [\"arm0.plant\"]\n";
  file.close();
  const RunResult moved = runCommand({ARM_ARMCTL_BIN, "--deployment", deployment, "--arm", "arm2", "move-joints", "10",
                                      "20", "30", "--timeout", "60"},
                                     std::chrono::seconds(90), dir + "/armctl-arm2.log");
  ASSERT_EQ(moved.exit_status, 0) << moved.output << arms[2]->diagnostics();
  ArmSystem& moved_arm = *arms[2];
  ASSERT_TRUE(moved_arm.waitFor([&] { return moved_arm.listener().status().targets_accepted == 2; }));
  const double deg = M_PI / 180.0;
  ASSERT_TRUE(moved_arm.waitFor([&] {
    return near(moved_arm.listener().state().position, {10 * deg, 20 * deg, 30 * deg}, 2e-3);
  })) << moved_arm.diagnostics();
  for (size_t i : {0u, 1u, 3u}) {
    EXPECT_EQ(arms[i]->listener().status().targets_accepted, 1) << prefixes[i] << " took arm2's target";
    EXPECT_TRUE(near(arms[i]->listener().state().position, targets[i], 2e-3)) << prefixes[i];
  }
  const RunResult unknown = runCommand({ARM_ARMCTL_BIN, "--deployment", deployment, "--arm", "arm9", "watch"},
                                       std::chrono::seconds(30));
  EXPECT_EQ(unknown.exit_status, 2);
  EXPECT_NE(unknown.output.find("has no [arms.arm9] (its arms: arm0, arm1, arm2, arm3)"), std::string::npos)
      << unknown.output;
}

TEST(Authentication, AKeyFileOthersCanReadStopsTheProcessSayingSo) {
  const std::string dir = testDirectory("auth_open_key");
  const std::string key = dir + "/open.key";
  writeKey(key, 0644);
  const RunResult result = runCommand({ARM_CONTROLLER_BIN, "--lcm-url", privateLcmUrl(kStartPort), "--set",
                                       "security.key_file = '" + key + "'"},
                                      std::chrono::seconds(30));
  EXPECT_EQ(result.exit_status, 2);
  EXPECT_NE(result.output.find("mode 0644 lets others read or write it; it must be 0600 or narrower"), std::string::npos)
      << result.output;
}

TEST(Authentication, WithoutAKeyEveryStatusSaysUnauthenticated) {
  ArmSystem arm("auth_none", kStartPort);
  arm.startPlant(true);
  arm.startController();
  ASSERT_TRUE(arm.waitFor([&] { return arm.listener().hasStatus() && arm.listener().hasPlantStatus(); }))
      << arm.diagnostics();
  EXPECT_EQ(arm.listener().status().auth, "unauthenticated");
  EXPECT_EQ(arm.listener().plantStatus().auth, "unauthenticated");
  EXPECT_EQ(arm.listener().status().auth_key_id, "");
  EXPECT_TRUE(arm.reachedJointTarget({0.3, 0.3, 0.3})) << arm.diagnostics();
}

}  // namespace
}  // namespace arm::test::authentication_test
