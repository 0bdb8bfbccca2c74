// arm::BridgeNode's LCM side: ARM_STATE from the encoder estimates, ARM_COMMAND to torque frames, bad commands
// dropped and counted, and operator requests (the fixture: bridge_fixture.hpp).
#include "arm_lcm/message_conversions.hpp"
#include "bridge_fixture.hpp"

namespace arm::test {
namespace {

// ---- ARM_STATE and ARM_COMMAND ------------------------------------------------------------------------------

class BridgeMappingTest : public BridgeTest {
 protected:
  BridgeMappingTest()
      : BridgeTest(
            "[can]\n"
            "gear_ratios = [1.0, 10.0, 1.0]\n"
            "directions = [1, -1, 1]\n"
            "zero_offsets_turns = [0.0, 0.0, 0.25]\n"
            "torque_limit_Nm = [20.0, 20.0, 8.0]\n",
            /*emulate=*/false) {}
};

TEST_F(BridgeMappingTest, ArmStateIsTheJointSideOfTheEncoderEstimates) {
  armByHand();
  // Node 1 (direct): 0.25 turn = pi/2 rad, -0.5 turn/s = -pi rad/s.
  // Node 2 (gear 10, direction -1): -2.5 turns = -1 * -2.5 * 2 pi / 10 = pi/2 rad; 5 turns/s = -pi rad/s.
  // Node 3 (offset 0.25 turn): 0.5 turn = (0.5 - 0.25) * 2 pi = pi/2 rad; 1 turn/s = 2 pi rad/s.
  sendEstimates(1, 0.25f, -0.5f);
  sendEstimates(2, -2.5f, 5.0f);
  sendEstimates(3, 0.5f, 1.0f);
  for (uint8_t node = 1; node <= 3; ++node) sendHeartbeat(node, AxisState::ClosedLoopControl);
  tick();
  bridge_.handleLcm(now_);
  ASSERT_TRUE(state_);
  ASSERT_EQ(state_->num_joints, 3);
  ASSERT_EQ(state_->position.size(), 3u);
  EXPECT_NEAR(state_->position[0], kPi / 2.0, 1e-6);
  EXPECT_NEAR(state_->position[1], kPi / 2.0, 1e-6);
  EXPECT_NEAR(state_->position[2], kPi / 2.0, 1e-6);
  EXPECT_NEAR(state_->velocity[0], -kPi, 1e-6);
  EXPECT_NEAR(state_->velocity[1], -kPi, 1e-6);
  EXPECT_NEAR(state_->velocity[2], 2.0 * kPi, 1e-6);
  EXPECT_EQ(state_->command_seq, -1) << "no command applied yet";
  EXPECT_EQ(state_->torque, (std::vector<double>{0.0, 0.0, 0.0}));
}

TEST_F(BridgeMappingTest, ArmStateSeqCountsUpOnePerTick) {
  armByHand();
  tickWithFeedback();
  bridge_.handleLcm(now_);
  ASSERT_TRUE(state_);
  const int64_t first = state_->seq;
  tickWithFeedback();
  bridge_.handleLcm(now_);
  EXPECT_EQ(state_->seq, first + 1);
}

TEST_F(BridgeMappingTest, CommandsBecomeMotorSideTorqueFramesClampedToTheLimits) {
  armByHand();
  tickWithFeedback();
  bridge_can_.clearSent();
  // Joint side (2, 5, 30) N m. Node 1: 2.0f = 0x40000000. Node 2: -1 * 5 / 10 = -0.5f = 0xBF000000.
  // Node 3: 30 clamped to its 8 N m limit: 8.0f = 0x41000000.
  publishCommand({2.0, 5.0, 30.0});
  bridge_.handleLcm(now_);
  std::vector<CanFrame> sent = bridge_can_.takeSent();
  ASSERT_EQ(sent.size(), 3u);
  expectFrame(sent[0], 0x02E, 4, {0x00, 0x00, 0x00, 0x40});
  expectFrame(sent[1], 0x04E, 4, {0x00, 0x00, 0x00, 0xBF});
  expectFrame(sent[2], 0x06E, 4, {0x00, 0x00, 0x00, 0x41});

  tickWithFeedback();
  bridge_.handleLcm(now_);
  ASSERT_TRUE(state_);
  EXPECT_EQ(state_->command_seq, command_seq_) << "ARM_STATE names the command applied";
  EXPECT_EQ(state_->torque, (std::vector<double>{2.0, 5.0, 8.0})) << "joint side, after the clamp";

  // (-30, -16, -9): node 1 -30 -> -20 = 0xC1A00000; node 2 -16 -> 1.6f = 0x3FCCCCCD; node 3 -9 -> -8 = 0xC1000000.
  bridge_can_.clearSent();
  publishCommand({-30.0, -16.0, -9.0});
  bridge_.handleLcm(now_);
  sent = bridge_can_.takeSent();
  ASSERT_EQ(sent.size(), 3u);
  expectFrame(sent[0], 0x02E, 4, {0x00, 0x00, 0xA0, 0xC1});
  expectFrame(sent[1], 0x04E, 4, {0xCD, 0xCC, 0xCC, 0x3F});
  expectFrame(sent[2], 0x06E, 4, {0x00, 0x00, 0x00, 0xC1});

  // Within the limits: not clamped.
  publishCommand({1.0, 1.0, 1.0});
  bridge_.handleLcm(now_);

  const arm::bridge_status_t s = status();
  EXPECT_EQ(s.commands_received, 3);
  EXPECT_EQ(s.commands_clamped, 2);
  EXPECT_DOUBLE_EQ(bridge_.axis(2).commanded_torque_Nm, 1.0);
}

TEST_F(BridgeMappingTest, CommandsBeforeArmingAreNotSent) {
  bridge_.start(now_);
  bridge_can_.clearSent();
  publishCommand({1.0, 1.0, 1.0});
  bridge_.handleLcm(now_);
  EXPECT_TRUE(framesOf(bridge_can_.takeSent(), 1, odrive::Cmd::SetInputTorque).empty());
}

// ---- bad commands -------------------------------------------------------------------------------------------

TEST_F(BridgeTest, BadCommandsAreDroppedCountedAndSendNothing) {
  armWithEmulator();
  tick();
  auto expectNothingSentFor = [&](const std::string& what) {
    SCOPED_TRACE(what);
    bridge_can_.clearSent();
    bridge_.handleLcm(now_);
    EXPECT_TRUE(bridge_can_.sent().empty()) << bridge_can_.sent().size() << " frames sent";
  };

  arm::joint_command_t two_joints;
  two_joints.utime = 0;
  two_joints.state_seq = -1;
  two_joints.seq = 1;
  sizeForJoints(two_joints, 2);
  two_joints.torque = {1.0, 1.0};
  ASSERT_TRUE(command_publisher_.publish(two_joints));
  expectNothingSentFor("num_joints 2");

  arm::joint_command_t nan_command;
  nan_command.utime = 0;
  nan_command.state_seq = -1;
  nan_command.seq = 2;
  sizeForTheArm(nan_command);
  nan_command.torque = {1.0, std::numeric_limits<double>::quiet_NaN(), 1.0};
  ASSERT_TRUE(command_publisher_.publish(nan_command));
  expectNothingSentFor("NaN");

  arm::joint_command_t inf_command = nan_command;
  inf_command.torque = {std::numeric_limits<double>::infinity(), 0.0, 0.0};
  ASSERT_TRUE(command_publisher_.publish(inf_command));
  expectNothingSentFor("Inf");

  const std::string garbage = "certainly not a joint_command_t";
  ASSERT_TRUE(lcm_.publish(channels_.command, garbage.data(), garbage.size()));
  expectNothingSentFor("garbage");

  // A valid command cut short by one byte.
  arm::joint_command_t good;
  good.utime = 0;
  good.state_seq = -1;
  good.seq = 3;
  sizeForTheArm(good);
  good.torque = {1.0, 1.0, 1.0};
  std::vector<uint8_t> bytes(static_cast<size_t>(good.getEncodedSize()));
  ASSERT_EQ(good.encode(bytes.data(), 0, static_cast<int>(bytes.size())), static_cast<int>(bytes.size()));
  ASSERT_TRUE(lcm_.publish(channels_.command, bytes.data(), bytes.size() - 1));
  expectNothingSentFor("truncated");

  // num_joints says 1000 in a short message.
  std::vector<uint8_t> huge = bytes;
  huge[8 + 24 + 0] = 0x00;
  huge[8 + 24 + 1] = 0x00;
  huge[8 + 24 + 2] = 0x03;
  huge[8 + 24 + 3] = 0xE8;
  ASSERT_TRUE(lcm_.publish(channels_.command, huge.data(), huge.size()));
  expectNothingSentFor("num_joints 1000");

  arm::bridge_status_t s = status();
  EXPECT_EQ(s.dropped_wrong_size, 1);
  EXPECT_EQ(s.dropped_non_finite, 2);
  EXPECT_EQ(s.dropped_undecodable, 3);
  EXPECT_EQ(s.commands_received, 0);
  EXPECT_EQ(bridge_.state(), BridgeState::Armed);

  // The same path accepts a good command: three torque frames when it answers the newest state...
  ASSERT_TRUE(state_);
  good.state_seq = state_->seq;
  bytes.resize(static_cast<size_t>(good.getEncodedSize()));
  ASSERT_EQ(good.encode(bytes.data(), 0, static_cast<int>(bytes.size())), static_cast<int>(bytes.size()));
  bridge_can_.clearSent();
  ASSERT_TRUE(lcm_.publish(channels_.command, bytes.data(), bytes.size()));
  bridge_.handleLcm(now_);
  EXPECT_EQ(bridge_can_.sent().size(), 3u);
  s = status();
  EXPECT_EQ(s.commands_received, 1);

  // ...and none for one that answers an older state: it is counted as stale.
  good.state_seq = state_->seq - 1;
  ASSERT_EQ(good.encode(bytes.data(), 0, static_cast<int>(bytes.size())), static_cast<int>(bytes.size()));
  bridge_can_.clearSent();
  ASSERT_TRUE(lcm_.publish(channels_.command, bytes.data(), bytes.size()));
  bridge_.handleLcm(now_);
  EXPECT_TRUE(bridge_can_.sent().empty());
  s = status();
  EXPECT_EQ(s.commands_received, 2);
  EXPECT_EQ(s.commands_stale, 1);
}

TEST_F(BridgeTest, AGarbageBridgeCommandIsDroppedAndAnUnknownActionIgnored) {
  armWithEmulator();
  const std::string garbage = "arm";
  ASSERT_TRUE(lcm_.publish(channels_.bridge_command, garbage.data(), garbage.size()));
  bridge_.handleLcm(now_);
  EXPECT_EQ(status().dropped_undecodable, 1);
  bridge_can_.clearSent();
  publishBridgeCommand("fly");
  bridge_.handleLcm(now_);
  EXPECT_TRUE(bridge_can_.sent().empty());
  EXPECT_EQ(bridge_.state(), BridgeState::Armed);
}

// ---- operator requests --------------------------------------------------------------------------------------

TEST_F(BridgeTest, ARepeatedOperatorRequestIsActedOnOnceAndAcknowledgedInTheStatus) {
  armWithEmulator();
  arm::bridge_command_t command;
  command.utime = 4242;
  command.action = "disarm";
  ASSERT_TRUE(bridge_command_publisher_.publish(command));
  bridge_.handleLcm(now_);
  ASSERT_EQ(bridge_.state(), BridgeState::Idle);
  bridge_.publishStatus(now_);
  bridge_.handleLcm(now_);
  ASSERT_TRUE(status_);
  EXPECT_EQ(status_->operator_command_utime, 4242) << "the sender sees its request was acted on";

  // armctl repeats a request until it sees that; the repeat of an old "arm" must not re-arm later.
  command.utime = 4243;
  command.action = "arm";
  ASSERT_TRUE(bridge_command_publisher_.publish(command));
  bridge_.handleLcm(now_);
  ASSERT_EQ(bridge_.state(), BridgeState::Arming);
  for (int i = 0; i < 300 && bridge_.state() != BridgeState::Armed; ++i) tick();
  ASSERT_EQ(bridge_.state(), BridgeState::Armed);
  bridge_can_.clearSent();
  ASSERT_TRUE(bridge_command_publisher_.publish(command));  // the same request again
  bridge_.handleLcm(now_);
  EXPECT_EQ(bridge_.state(), BridgeState::Armed) << "a repeat does not restart arming";
  EXPECT_TRUE(bridge_can_.takeSent().empty());
}

}  // namespace
}  // namespace arm::test
