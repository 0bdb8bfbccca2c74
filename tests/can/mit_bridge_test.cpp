// arm-bridge over MIT-mode drives (the plant's emulator), in-process: how it arms, polls, sends impedance, and
// what its watchdogs do when a motor goes silent or the controller does.
#include <algorithm>

#include "mit_fixture.hpp"

namespace arm::test {
namespace {

namespace mit = can::mit;
using can::CanFrame;

bool isEnter(const CanFrame& f) { return mit::isSpecialFrame(f) && f.data[7] == 0xFC; }
bool isExit(const CanFrame& f) { return mit::isSpecialFrame(f) && f.data[7] == 0xFD; }

TEST_F(MitBridgeTest, ArmsEachMotorWithAZeroCommandBeforeMotorMode) {
  bridge_.arm(now_);
  const std::vector<CanFrame> sent = bridge_can_.takeSent();
  for (uint32_t motor = 1; motor <= 3; ++motor) {
    const std::vector<CanFrame> to = framesTo(sent, motor);
    ASSERT_GE(to.size(), 2u) << "motor " << motor;
    const auto zero = mit::decodeCommand(to[0], ranges(0));
    ASSERT_TRUE(zero.has_value()) << "the first frame to motor " << motor << " is a command";
    EXPECT_EQ(zero->kp, 0.0);
    EXPECT_EQ(zero->kd, 0.0);
    EXPECT_NEAR(zero->torque_Nm, 0.0, 36.0 / 4095);  // one step of the 12-bit torque
    EXPECT_TRUE(isEnter(to[1])) << "then enter motor mode";
  }
  for (int i = 0; i < 20 && bridge_.state() != BridgeState::Armed; ++i) tick();
  ASSERT_EQ(bridge_.state(), BridgeState::Armed) << bridge_.message();
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_TRUE(drives_.axis(j).motor_mode);
    EXPECT_STREQ(bridge_.axis(j).state_name, "MOTOR_MODE");
  }
}

TEST_F(MitBridgeTest, PollsEveryMotorOnceATickAndPublishesOneStatePerRoundOfAnswers) {
  armAndWait();
  command_ = ActuatorCommand::pureTorque(JointVector(0.5, -0.25, 0.01));
  run(5);
  const int states_before = states_received_;
  for (int i = 0; i < 100; ++i) {
    const std::vector<CanFrame> sent = tick();
    ASSERT_EQ(sent.size(), 3u) << "tick " << i;
    for (uint32_t motor = 1; motor <= 3; ++motor) EXPECT_EQ(framesTo(sent, motor).size(), 1u);
  }
  EXPECT_EQ(states_received_ - states_before, 100) << "one state per tick, from the answers";
  ASSERT_TRUE(state_.has_value());
  EXPECT_EQ(state_->command_seq, command_seq_ - 1) << "the state reports the command sent at its tick";
}

// Joint 1 behind a 2:1 gear turning the other way, joint 2 an AK60-6 (other ranges).
class MitGearedBridgeTest : public MitBridgeTest {
 protected:
  MitGearedBridgeTest()
      : MitBridgeTest(std::string(kMitConfig) +
                      "gear_ratios = [2.0, 1.0, 1.0]\ndirections = [-1, 1, 1]\n"
                      "torque_limit_Nm = [60.0, 20.0, 20.0]\n"  // the impedance's effort within it, unscaled
                      "[can.mit]\nmodels = [\"AK80-9\", \"AK60-6\", \"AK80-9\"]\n") {}
};

TEST_F(MitGearedBridgeTest, SendsTheNewestCommandWithItsImpedanceMappedThroughTheGear) {
  armAndWait();
  ActuatorCommand c;
  c.torque_Nm = JointVector(2.0, 1.0, 0.0);
  c.position_ref_rad = JointVector(0.5, -0.2, 0.0);
  c.velocity_ref_rad_s = JointVector(0.1, 0.0, 0.0);
  c.stiffness_Nm_rad = JointVector(40.0, 30.0, 0.0);
  c.damping_Nm_s_rad = JointVector(2.0, 1.0, 0.0);
  const auto [j1, j2] = sentToMotors1And2(c);
  // Joint 1, motor side: torque -2/2 = -1 N m; angle -2 x 0.5 rad; gains / 2^2 (the direction cancels).
  EXPECT_NEAR(j1.torque_Nm, -1.0, 36.0 / 4095);
  EXPECT_NEAR(j1.position_rad, -1.0, 25.0 / 65535);
  EXPECT_NEAR(j1.velocity_rad_s, -0.2, 100.0 / 4095);
  EXPECT_NEAR(j1.kp, 10.0, 500.0 / 4095);
  EXPECT_NEAR(j1.kd, 0.5, 5.0 / 4095);
  // Joint 2 on AK60-6 ranges (T +-15, V +-45): decoded with them, it reads back what was sent.
  EXPECT_NEAR(j2.torque_Nm, 1.0, 30.0 / 4095);
  EXPECT_NEAR(j2.position_rad, -0.2, 25.0 / 65535);
  EXPECT_NEAR(j2.kp, 30.0, 500.0 / 4095);
  EXPECT_NEAR(j2.kd, 1.0, 5.0 / 4095);
  // The emulated drive applies the same law at the joint: 2 + 40 (0.5 - q) + 2 (0.1 - w) on joint 1.
  run(2);
  const ActuatorCommand applied = drives_.actuation(now_);
  EXPECT_NEAR(applied.stiffness_Nm_rad[0], 40.0, 4 * 500.0 / 4095);
  EXPECT_NEAR(applied.position_ref_rad[0], 0.5, 25.0 / 65535);
  EXPECT_NEAR(applied.torque_Nm[0], 2.0, 2 * 36.0 / 4095);
}

TEST_F(MitBridgeTest, WaitsForTheControllersAnswerThenPollsWithTheCommandTheDrivesHad) {
  armAndWait();
  command_ = ActuatorCommand::pureTorque(JointVector(0.5, 0.0, 0.0));
  run(5);
  command_.reset();  // the controller misses a state
  EXPECT_TRUE(tick().empty()) << "within bridge.answer_wait_ms past the period: no round yet";
  const std::vector<CanFrame> poll = tick();
  ASSERT_EQ(poll.size(), 3u) << "then a poll, so that the feedback goes on";
  const auto j1 = mit::decodeCommand(framesTo(poll, 1).at(0), ranges(0));
  ASSERT_TRUE(j1.has_value());
  EXPECT_NEAR(j1->torque_Nm, 0.5, 36.0 / 4095) << "with the command the drives had";
  command_ = ActuatorCommand::pureTorque(JointVector(0.25, 0.0, 0.0));
  const std::vector<CanFrame> next = tick();
  EXPECT_EQ(next.size(), 3u) << "an answer goes out as soon as it comes";
}

TEST_F(MitBridgeTest, AnErrorCodeInAReplyFaultsTheBridgeWithItsName) {
  armAndWait();
  command_ = ActuatorCommand::pureTorque(JointVector::Zero());
  run(5);
  drives_.reportError(2, 1);  // over-temperature, in every reply of newer CubeMars firmware
  run(2);
  ASSERT_EQ(bridge_.state(), BridgeState::Fault);
  EXPECT_NE(bridge_.message().find("node 3 (joint 3) reports axis error OVER_TEMPERATURE"), std::string::npos)
      << bridge_.message();
  EXPECT_FALSE(drives_.axis(0).motor_mode) << "every motor leaves motor mode";
}

TEST_F(MitBridgeTest, ASilentMotorFaultsTheBridgeAndNamesIt) {
  armAndWait();
  command_ = ActuatorCommand::pureTorque(JointVector::Zero());
  run(10);
  drives_.silence(1);
  const int timeout_ms = static_cast<int>(config_.bridge.encoder_timeout_ms);
  run(timeout_ms - 5);
  EXPECT_EQ(bridge_.state(), BridgeState::Armed) << "not before its timeout: " << bridge_.message();
  run(10);
  ASSERT_EQ(bridge_.state(), BridgeState::Fault);
  EXPECT_NE(bridge_.message().find("node 2 (joint 2) went silent: no answer"), std::string::npos) << bridge_.message();
  // The others leave motor mode: a zero command, then exit.
  EXPECT_FALSE(drives_.axis(0).motor_mode);
  EXPECT_FALSE(drives_.axis(2).motor_mode);
}

TEST_F(MitBridgeTest, WithoutCommandsItSendsZeroCommandsThenLeavesMotorMode) {
  armAndWait();
  command_ = ActuatorCommand::pureTorque(JointVector(1.0, 1.0, 0.1));
  run(20);
  command_.reset();  // the controller stops
  const int zero_after = static_cast<int>(config_.bridge.command_timeout_ms) + 2;
  run(zero_after);
  const std::vector<CanFrame> zeroing = tick();
  for (uint32_t motor = 1; motor <= 3; ++motor) {
    const auto c = mit::decodeCommand(framesTo(zeroing, motor).at(0), ranges(0));
    ASSERT_TRUE(c.has_value());
    EXPECT_EQ(c->kp, 0.0);
    EXPECT_NEAR(c->torque_Nm, 0.0, 36.0 / 4095) << "zero torque after " << zero_after << " ms of silence";
  }
  EXPECT_EQ(bridge_.state(), BridgeState::Armed);
  bool exited = false;
  for (int i = 0; i < static_cast<int>(config_.bridge.idle_timeout_ms) && !exited; ++i) {
    const std::vector<CanFrame> sent = tick();
    exited = std::any_of(sent.begin(), sent.end(), isExit);
  }
  EXPECT_TRUE(exited) << "exit motor mode within the idle timeout";
  EXPECT_EQ(bridge_.state(), BridgeState::Idle) << bridge_.message();
  tick();  // the drives hear it
  for (int j = 0; j < kNumJoints; ++j) EXPECT_FALSE(drives_.axis(j).motor_mode);
  const int states = states_received_;
  run(10);
  EXPECT_EQ(states_received_ - states, 10) << "disarmed, the motors are still polled and the state goes on";
}

TEST_F(MitBridgeTest, AGainOrTorqueBeyondTheDrivesRangeSaturatesAtItAndIsCountedNotRefused) {
  armAndWait();
  // AK80-9 everywhere (the default): torque +-18 N m, kp up to 500, kd up to 5. A hold such as the reflexes' asks
  // joint 1 for more damping than that: refused, the arm would fall under gravity; saturated, it is held.
  ActuatorCommand c;
  c.torque_Nm = JointVector(19.5, 1.0, 0.0);
  c.position_ref_rad = JointVector::Zero();  // where the arm starts: the effort stays within can.torque_limit_Nm
  c.stiffness_Nm_rad = JointVector(40.0, 600.0, 1.0);
  c.damping_Nm_s_rad = JointVector(24.0, 1.0, 0.1);
  const auto [j1, j2] = sentToMotors1And2(c);
  EXPECT_NEAR(j1.torque_Nm, 18.0, 36.0 / 4095) << "the drive's torque range";
  EXPECT_NEAR(j1.kd, 5.0, 5.0 / 4095) << "its kd range";
  EXPECT_NEAR(j1.kp, 40.0, 500.0 / 4095) << "what fits stays";
  EXPECT_NEAR(j2.kp, 500.0, 500.0 / 4095) << "its kp range";
  EXPECT_NEAR(j2.kd, 1.0, 5.0 / 4095);
  bridge_.publishStatus(now_);
  chain_.lcm.handleReady();
  ASSERT_TRUE(status_.has_value());
  EXPECT_GE(status_->commands_fitted, 3);
  EXPECT_EQ(status_->commands_unexpressible, 0);
  EXPECT_EQ(drives_.actuation(now_).damping_Nm_s_rad[0], j1.kd) << "the drive applies the saturated damping";
}

}  // namespace
}  // namespace arm::test
