// Bad input and a dying controller, against the real processes over real LCM.
#include <arm/joint_command_t.hpp>
#include <arm/joint_state_t.hpp>
#include <arm/joint_target_t.hpp>
#include <arm/pose_target_t.hpp>
#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>
#include <limits>
#include <random>

#include "arm_lcm/drop_reporter.hpp"
#include "arm_lcm/message_checks.hpp"
#include "arm_lcm/message_conversions.hpp"
#include "arm_math/kinematics.hpp"
#include "arm_system.hpp"

namespace arm::test {
namespace {

template <class Message>
std::vector<uint8_t> encode(const Message& m) {
  std::vector<uint8_t> bytes(static_cast<size_t>(m.getEncodedSize()));
  m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

// Everything a broken or hostile sender might put on a channel that carries a typed message.
std::vector<std::vector<uint8_t>> garbageFor(const std::vector<uint8_t>& valid, std::mt19937& rng) {
  std::vector<std::vector<uint8_t>> out;
  std::uniform_int_distribution<int> byte(0, 255);
  for (int n = 0; n < 20; ++n) {
    std::vector<uint8_t> random(static_cast<size_t>(1 + n * 7));
    for (auto& b : random) b = static_cast<uint8_t>(byte(rng));
    out.push_back(random);
  }
  out.emplace_back();                                                   // empty
  out.emplace_back(valid.begin(), valid.begin() + valid.size() / 2);    // truncated
  auto longer = valid;
  longer.push_back(0);
  out.push_back(longer);                                                // one byte too many
  for (size_t i = 8; i < valid.size(); i += 3) {                        // single corrupted bytes
    auto corrupted = valid;
    corrupted[i] = 0xFF;
    out.push_back(corrupted);
  }
  return out;
}

arm::joint_command_t command(int32_t joints, double torque) {
  arm::joint_command_t c;
  c.utime = 1;
  c.seq = 1;
  c.state_seq = 0;
  sizeForJoints(c, joints);
  c.torque.assign(static_cast<size_t>(joints), torque);
  return c;
}

arm::joint_state_t state(int32_t joints, double value) {
  arm::joint_state_t s;
  s.utime = 1;
  s.seq = 1000000;
  s.command_seq = -1;
  s.num_joints = joints;
  s.position.assign(static_cast<size_t>(joints), value);
  s.velocity.assign(static_cast<size_t>(joints), value);
  s.torque.assign(static_cast<size_t>(joints), value);
  return s;
}

TEST(Robustness, GarbageOnEveryChannelIsDroppedAndCountedAndBothProcessesKeepWorking) {
  ArmSystem arm("garbage", 7821);
  arm.startPlant(true);
  arm.startController();
  ASSERT_TRUE(arm.waitFor([&] { return arm.listener().hasStatus() && arm.listener().hasPlantStatus(); }))
      << arm.diagnostics();

  // First one message of each kind, each counted once. Nothing else is garbage yet, and a datagram on loopback
  // is lost only when its socket's buffer is full, which lockstep traffic never fills: so each is sent once.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto& plant = arm.listener().plantStatus();
  const auto& controller = arm.listener().status();
  const auto counted = [&](const std::string& channel, const std::vector<uint8_t>& bytes, const int64_t& counter) {
    const int64_t before = counter;
    arm.publishRaw(channel, bytes);
    return arm.waitFor([&] { return counter > before; }) && counter == before + 1;
  };
  const auto& ch = arm.channels();
  arm::joint_target_t joints{};
  joints.num_joints = 3;
  EXPECT_TRUE(counted(ch.command, {1, 2, 3}, plant.dropped_undecodable));
  EXPECT_TRUE(counted(ch.command, encode(command(2, 0.0)), plant.dropped_wrong_size));
  EXPECT_TRUE(counted(ch.command, encode(command(3, nan)), plant.dropped_non_finite));
  EXPECT_TRUE(counted(ch.state, {1, 2, 3}, controller.dropped_undecodable));
  EXPECT_TRUE(counted(ch.state, encode(state(4, 0.0)), controller.dropped_wrong_size));
  EXPECT_TRUE(counted(ch.state, encode(state(3, nan)), controller.dropped_non_finite));
  joints.position = {nan, 0.0, 0.0};
  EXPECT_TRUE(counted(ch.joint_target, encode(joints), controller.dropped_non_finite));
  EXPECT_TRUE(counted(ch.pose_target, {9, 9}, controller.dropped_undecodable));

  // Then a burst of garbage on every channel. It may overflow a socket's buffer, so not every one of these
  // reaches a handler; what counts is that both processes survive it.
  std::mt19937 rng(20261212);
  arm::pose_target_t pose{};
  pose.x = 0.3;
  joints.position = {0.1, 0.2, 0.3};
  const std::vector<std::pair<std::string, std::vector<uint8_t>>> valid = {
      {ch.command, encode(command(3, 0.0))},   {ch.state, encode(state(3, 0.0))},
      {ch.pose_target, encode(pose)},          {ch.joint_target, encode(joints)},
      {ch.controller_status, encode(state(3, 0.0))}, {ch.plant_status, encode(command(3, 0.0))}};
  // A corruption that still decodes as a valid command is no garbage but a second controller, which the
  // plant must refuse to follow (FaultInjection.ForgedWellFormedCommandIsASecondControllerAndTheBrakesHold).
  const auto forgedCommand = [](const std::vector<uint8_t>& bytes) {
    arm::joint_command_t decoded;
    return !decodeAndCheck(decoded, bytes.data(), bytes.size()).has_value();
  };
  for (int round = 0; round < 3; ++round) {
    for (const auto& [channel, bytes] : valid) {
      for (const auto& g : garbageFor(bytes, rng)) {
        if (channel == ch.command && forgedCommand(g)) continue;
        arm.publishRaw(channel, g);
      }
    }
  }

  // ...and both processes still run and still move the arm.
  EXPECT_TRUE(arm.plant().running());
  EXPECT_TRUE(arm.controller().running());
  const int64_t id = arm.sendPoseTarget(0.2, 0.25, 1.0);
  ASSERT_TRUE(arm.waitFor([&] { return arm.targetSettled(id); })) << arm.diagnostics();
  EXPECT_EQ(arm.listener().status().mode, "holding");
}

TEST(Robustness, KilledControllerMakesThePlantApplyZeroTorqueAfterItsTimeout) {
  ArmSystem arm("kill-controller", 7822);
  arm.startPlant(/*lockstep=*/false);  // real time: the timeout is about wall-clock silence
  arm.startController();
  const int64_t id = arm.sendPoseTarget(0.1, 0.3, 1.5);
  ASSERT_TRUE(arm.waitFor([&] { return arm.listener().hasStatus() && arm.listener().status().target_utime == id &&
                                       arm.listener().status().mode == "moving"; }))
      << arm.diagnostics();
  ASSERT_TRUE(arm.waitFor([&] { return arm.listener().plantStatus().command_link == "active"; }));

  arm.stopController(SIGKILL);
  ASSERT_TRUE(arm.waitFor([&] { return arm.listener().plantStatus().command_link == "timeout"; }))
      << arm.diagnostics();
  EXPECT_GE(arm.listener().plantStatus().command_timeouts, 1);
  EXPECT_NE(arm.listener().plantStatus().message.find("zero torque"), std::string::npos);

  // From now on every state reports zero applied torque and no command, and the arm falls.
  ASSERT_TRUE(arm.waitTicks(5));
  const auto& p0 = arm.listener().state().position;
  const JointVector q_before(p0[0], p0[1], p0[2]);
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(arm.waitTicks(5));
    const auto& s = arm.listener().state();
    EXPECT_EQ(s.command_seq, -1);
    for (int j = 0; j < 3; ++j) EXPECT_EQ(s.torque[j], 0.0);
  }
  const auto& p1 = arm.listener().state().position;
  EXPECT_GT((JointVector(p1[0], p1[1], p1[2]) - q_before).norm(), 1e-4) << "with no torque, gravity moves the arm";
  EXPECT_TRUE(arm.plant().running());

  // A new controller takes over from where the arm is.
  arm.startController();
  ASSERT_TRUE(arm.waitFor([&] { return arm.listener().plantStatus().command_link == "active"; }))
      << arm.diagnostics();
}

TEST(Robustness, LockstepPlantWaitsForItsFirstCommandAndClampsTorqueToItsLimit) {
  ArmSystem arm("plant-clamp", 7823);
  arm.startPlant(/*lockstep=*/true);
  // No controller: the plant holds the start pose and resends state 0.
  ASSERT_TRUE(arm.waitFor([&] { return arm.listener().hasState() && arm.listener().hasPlantStatus(); }))
      << arm.diagnostics();
  EXPECT_EQ(arm.listener().state().seq, 0);
  EXPECT_EQ(arm.listener().state().command_seq, -1);
  EXPECT_EQ(arm.listener().plantStatus().command_link, "waiting");

  // A command far beyond the actuators' 20 N m answers state 0: one step at the clamped torque.
  arm::joint_command_t huge = command(3, 1e6);
  huge.seq = 7;
  huge.state_seq = 0;
  arm.publishRaw(arm.channels().command, encode(huge));
  ASSERT_TRUE(arm.waitFor([&] { return arm.listener().state().seq == 1; })) << arm.diagnostics();
  const auto& s = arm.listener().state();
  EXPECT_EQ(s.command_seq, 7);
  for (int j = 0; j < 3; ++j) EXPECT_EQ(s.torque[j], 20.0);
  // The seed model's first step from rest at q = 0: w = -g dT + dT T / (M L), with M1 L1 = 1.5 * 0.2.
  EXPECT_NEAR(s.velocity[0], -9.81e-3 + 1e-3 * 20.0 / (1.5 * 0.2), 1e-15);
  EXPECT_EQ(s.position[0], 0.0);
  ASSERT_TRUE(arm.waitFor([&] { return arm.listener().plantStatus().commands_clamped == 1; })) << arm.diagnostics();
}

TEST(Robustness, SigtermStopsEveryProcessCleanlyWithASummary) {
  ArmSystem arm("sigterm", 7824);
  arm.startPlant(/*lockstep=*/true);
  arm.startController();
  ASSERT_TRUE(arm.waitFor([&] { return arm.listener().hasStatus() && arm.listener().state().seq > 10; }))
      << arm.diagnostics();
  arm.controller().signal(SIGTERM);
  arm.plant().signal(SIGTERM);
  EXPECT_EQ(arm.controller().wait(std::chrono::seconds(10)), 0);
  EXPECT_EQ(arm.plant().wait(std::chrono::seconds(10)), 0);
  // The logging thread must not take the signal: each process gets to print its summary.
  EXPECT_NE(arm.controller().log().find("arm-controller: stopping;"), std::string::npos) << arm.controller().log();
  EXPECT_NE(arm.plant().log().find("arm-plant: stopping after"), std::string::npos) << arm.plant().log();
}

}  // namespace
}  // namespace arm::test
