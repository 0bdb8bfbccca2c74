// arm-bridge as the last line before the motors: the start-up guard, two controllers, lost commands and the
// joint angle and velocity limits (the fixture: bridge_fixture.hpp).
#include "arm_lcm/message_conversions.hpp"
#include "bridge_fixture.hpp"

namespace arm::test {
namespace {

// A controller that was already streaming when the bridge started: its commands answer states this
// bridge never published.
void publishForeignCommand(Publisher<arm::joint_command_t>& publisher, int64_t seq, int64_t state_seq) {
  arm::joint_command_t command;
  command.utime = 1;
  command.seq = seq;
  command.state_seq = state_seq;
  sizeForTheArm(command);
  command.torque = {1.0, 1.0, 1.0};
  ASSERT_TRUE(publisher.publish(command));
}

TEST_F(BridgeTest, StartUpGuardDefersArmingWhileAnOlderSessionIsStreaming) {
  // Commands for state 5000 (some other state source's numbering) arrive before the bridge published any.
  int64_t seq = 70000;
  publishForeignCommand(command_publisher_, seq++, 5000);
  bridge_.handleLcm(now_);
  EXPECT_TRUE(bridge_.guarded());
  EXPECT_EQ(status().command_session, "guarded");

  bridge_.arm(now_);
  EXPECT_EQ(bridge_.state(), BridgeState::Idle) << "no arming while guarded";
  EXPECT_TRUE(contains(bridge_.message(), "arming deferred")) << bridge_.message();
  for (int i = 0; i < 200; ++i) {  // the old session keeps streaming: still no arming frames, no torque
    publishForeignCommand(command_publisher_, seq++, 5000 + i);
    const std::vector<CanFrame> sent = tick();
    EXPECT_TRUE(framesOf(sent, 1, odrive::Cmd::SetAxisState).empty()) << "tick " << i;
    EXPECT_TRUE(framesOf(sent, 1, odrive::Cmd::SetInputTorque).empty()) << "tick " << i;
  }
  EXPECT_EQ(bridge_.state(), BridgeState::Idle);

  // It stops: after command_timeout_ms of silence the deferred arm request goes ahead...
  const auto silence = static_cast<int>(config_.bridge.command_timeout_ms);
  run(silence + 2);
  EXPECT_FALSE(bridge_.guarded());
  for (int i = 0; i < 300 && bridge_.state() != BridgeState::Armed; ++i) tick();
  ASSERT_EQ(bridge_.state(), BridgeState::Armed) << bridge_.message();
  // ...and a fresh session, answering this bridge's states, is followed.
  command_ = JointVector{0.5, 0.5, 0.5};
  run(5);
  EXPECT_DOUBLE_EQ(bridge_.axis(0).commanded_torque_Nm, 0.5);
  EXPECT_EQ(status().command_session, "active");
}

TEST_F(BridgeTest, TwoControllersFaultTheBridgeAndArmingWaitsUntilBothStop) {
  armWithEmulator();
  command_ = JointVector{0.2, 0.2, 0.2};
  run(20);
  ASSERT_EQ(bridge_.state(), BridgeState::Armed);
  // A second controller answers the same states with its own seq.
  int64_t other_seq = 3;
  for (int i = 0; i < 5 && bridge_.state() == BridgeState::Armed; ++i) {
    tick();
    ASSERT_TRUE(state_);
    publishForeignCommand(command_publisher_, other_seq++, state_->seq);
    bridge_.handleLcm(now_);
  }
  ASSERT_EQ(bridge_.state(), BridgeState::Fault);
  EXPECT_TRUE(contains(bridge_.message(), "two controllers")) << bridge_.message();
  const std::vector<CanFrame> after = tick();
  for (uint8_t node = 1; node <= 3; ++node) {
    for (const CanFrame& f : framesOf(after, node, odrive::Cmd::SetInputTorque)) expectFrame(f, f.id, 4, kZeroTorque);
  }
  const arm::bridge_status_t s = status();
  EXPECT_EQ(s.command_session, "conflict");
  EXPECT_EQ(s.command_conflicts, 1);

  bridge_.arm(now_);  // the operator asks while both still publish: deferred
  run(10);
  EXPECT_EQ(bridge_.state(), BridgeState::Fault);
  EXPECT_TRUE(contains(bridge_.message(), "arming deferred")) << bridge_.message();
  command_.reset();  // both stop
  run(static_cast<int>(config_.bridge.command_timeout_ms) + 2);
  for (int i = 0; i < 300 && bridge_.state() != BridgeState::Armed; ++i) tick();
  EXPECT_EQ(bridge_.state(), BridgeState::Armed) << bridge_.message();
}

TEST_F(BridgeTest, GapsInTheCommandSeqAreCountedAsLost) {
  armWithEmulator();
  command_ = JointVector{0.1, 0.1, 0.1};
  run(10);
  command_seq_ += 4;  // four commands lost on the way
  run(10);
  EXPECT_EQ(status().commands_lost, 4);
}

class BridgeLimitTest : public BridgeTest {
 protected:
  BridgeLimitTest() : BridgeTest("[arm]\njoint_max_rad = [0.5, 3.14, 3.14]\njoint_velocity_limit_rad_s = [4.0, 4.0, 1.0]\n",
                                 /*emulate=*/false) {}
};

TEST_F(BridgeLimitTest, ATorquePushingPastAnAngleOrVelocityLimitIsCut) {
  armByHand();
  // Joint 1 at 0.6 rad, past its 0.5 rad limit; joint 3 turning at 1.5 rad/s, past its 1 rad/s limit.
  sendEstimates(1, static_cast<float>(0.6 / (2.0 * kPi)), 0.0f);
  sendEstimates(2, 0.0f, 0.0f);
  sendEstimates(3, 0.0f, static_cast<float>(1.5 / (2.0 * kPi)));
  for (uint8_t node = 1; node <= 3; ++node) sendHeartbeat(node, AxisState::ClosedLoopControl);
  tick();
  bridge_.handleLcm(now_);
  ASSERT_TRUE(state_);
  publishCommand({2.0, 2.0, 2.0});  // pushes joints 1 and 3 further
  bridge_.handleLcm(now_);
  EXPECT_DOUBLE_EQ(bridge_.axis(0).commanded_torque_Nm, 0.0);
  EXPECT_DOUBLE_EQ(bridge_.axis(1).commanded_torque_Nm, 2.0);
  EXPECT_DOUBLE_EQ(bridge_.axis(2).commanded_torque_Nm, 0.0);
  publishCommand({-2.0, 2.0, -2.0});  // back inside: allowed
  bridge_.handleLcm(now_);
  EXPECT_DOUBLE_EQ(bridge_.axis(0).commanded_torque_Nm, -2.0);
  EXPECT_DOUBLE_EQ(bridge_.axis(2).commanded_torque_Nm, -2.0);
  EXPECT_EQ(status().commands_limited, 1);
}

}  // namespace
}  // namespace arm::test
