// arm::BridgeNode's start-up: the arming frames, armed once every node answers, a node that never does, and
// the repeated arming frames (the fixture: bridge_fixture.hpp).
#include "bridge_fixture.hpp"

namespace arm::test {
namespace {

TEST_F(BridgeByHandTest, StartUpSendsTheArmingFramesToEveryNode) {
  bridge_.start(now_);
  const std::vector<CanFrame> sent = bridge_can_.takeSent();
  ASSERT_EQ(sent.size(), 9u);
  for (int j = 0; j < 3; ++j) {
    SCOPED_TRACE("node " + std::to_string(j + 1));
    const auto base = static_cast<uint32_t>((j + 1) << 5);  // 0x20, 0x40, 0x60
    const auto k = static_cast<size_t>(3 * j);
    expectFrame(sent[k + 0], base | 0x0B, 8, kTorquePassthrough);  // Set_Controller_Mode(torque, passthrough)
    expectFrame(sent[k + 1], base | 0x0E, 4, kZeroTorque);         // Set_Input_Torque(0)
    expectFrame(sent[k + 2], base | 0x07, 4, kClosedLoopRequest);  // Set_Axis_State(CLOSED_LOOP_CONTROL)
  }
  EXPECT_EQ(bridge_.state(), BridgeState::Arming);
}

TEST_F(BridgeByHandTest, ArmedOnlyOnceEveryNodeReportsClosedLoopAndEncoderEstimates) {
  bridge_.start(now_);
  tick();
  EXPECT_EQ(bridge_.state(), BridgeState::Arming);

  // Heartbeats in closed loop from every node, but no encoder estimate yet.
  for (uint8_t node = 1; node <= 3; ++node) sendHeartbeat(node, AxisState::ClosedLoopControl);
  tick();
  EXPECT_EQ(bridge_.state(), BridgeState::Arming) << "no encoder estimates yet";

  // Estimates from nodes 1 and 2 only: no ARM_STATE until the round is complete.
  sendEstimates(1, 0.0f, 0.0f);
  sendEstimates(2, 0.0f, 0.0f);
  tick();
  EXPECT_EQ(states_received_, 0) << "no ARM_STATE before every node has sent an encoder estimate";
  // Node 3's estimate completes the round, but node 3 still reports IDLE.
  sendEstimates(3, 0.0f, 0.0f);
  sendHeartbeat(3, AxisState::Idle);
  tick();
  EXPECT_EQ(states_received_, 1) << "one ARM_STATE per complete round of estimates";
  EXPECT_EQ(bridge_.state(), BridgeState::Arming) << "node 3 is not in closed loop";

  sendHeartbeat(3, AxisState::ClosedLoopControl);
  tick();
  EXPECT_EQ(bridge_.state(), BridgeState::Armed) << bridge_.message();
  EXPECT_EQ(bridge_.message(), "every axis in closed-loop torque control");
  EXPECT_TRUE(bridge_.axis(2).closed_loop);
  EXPECT_STREQ(bridge_.axis(2).state_name, "CLOSED_LOOP_CONTROL");
}

TEST_F(BridgeTest, StartUpWithEmulatedDrivesArmsEveryAxisInTorqueControl) {
  armWithEmulator();
  tick();  // the drives hear the frames of the last tick
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_EQ(drives_.axis(j).state, AxisState::ClosedLoopControl);
    EXPECT_EQ(drives_.axis(j).control_mode, odrive::ControlMode::TorqueControl);
    EXPECT_EQ(drives_.axis(j).errors, 0u);
  }
  const arm::bridge_status_t s = status();
  EXPECT_EQ(s.state, "armed");
  EXPECT_EQ(s.protocol, "odrive");
  ASSERT_EQ(s.num_axes, 3);
  EXPECT_EQ(s.node_id, (std::vector<int32_t>{1, 2, 3}));
  for (int j = 0; j < 3; ++j) {
    EXPECT_EQ(s.axis_state[static_cast<size_t>(j)], "CLOSED_LOOP_CONTROL");
    EXPECT_EQ(s.axis_error_text[static_cast<size_t>(j)], "none");
    EXPECT_GE(s.feedback_age_us[static_cast<size_t>(j)], 0);
  }
}

TEST_F(BridgeTest, StaysArmedWithEmulatedDrivesAndNoCommandsForSeconds) {
  // No controller yet: the bridge holds zero torque (which also feeds the drives' watchdogs) and stays armed.
  armWithEmulator();
  for (int i = 0; i < 3000; ++i) {
    const std::vector<CanFrame> sent = tick();
    ASSERT_EQ(bridge_.state(), BridgeState::Armed) << "tick " << i << ": " << bridge_.message();
    ASSERT_EQ(framesOf(sent, 2, odrive::Cmd::SetInputTorque).size(), 1u) << "tick " << i;
  }
  for (int j = 0; j < kNumJoints; ++j) EXPECT_EQ(drives_.axis(j).errors, 0u);
}

class BridgeStartupTimeoutTest : public BridgeTest {
 protected:
  BridgeStartupTimeoutTest() : BridgeTest("[bridge]\nstartup_timeout_ms = 500.0\n") {}
};

TEST_F(BridgeStartupTimeoutTest, ANodeThatNeverAnswersIsNamedWhenArmingTimesOut) {
  drives_.silence(1);  // joint 2 = node 2 never answers
  const int64_t started = now_;
  bridge_.start(now_);
  while (now_ <= started + 500 * kMs) {
    tick();
    ASSERT_EQ(bridge_.state(), BridgeState::Arming)
        << "at +" << (now_ - started - kMs) / kMs << " ms: " << bridge_.message();
  }
  tick();  // +501 ms: beyond bridge.startup_timeout_ms
  EXPECT_EQ(bridge_.state(), BridgeState::Fault);
  EXPECT_TRUE(contains(bridge_.message(), "node 2 (joint 2) did not answer")) << bridge_.message();
  EXPECT_TRUE(contains(bridge_.message(), "500 ms")) << bridge_.message();
  EXPECT_FALSE(contains(bridge_.message(), "node 1")) << bridge_.message();
  EXPECT_FALSE(contains(bridge_.message(), "node 3")) << bridge_.message();
}

TEST_F(BridgeByHandTest, AnAxisThatStaysIdleIsNamedWithItsState) {
  bridge_.start(now_);
  const int64_t started = now_;
  while (now_ <= started + 2001 * kMs) {
    sendHeartbeat(1, AxisState::ClosedLoopControl);
    sendHeartbeat(2, AxisState::ClosedLoopControl);
    sendHeartbeat(3, AxisState::Idle);
    for (uint8_t node = 1; node <= 3; ++node) sendEstimates(node, 0.0f, 0.0f);
    tick();
  }
  EXPECT_EQ(bridge_.state(), BridgeState::Fault);
  EXPECT_TRUE(contains(bridge_.message(), "node 3 (joint 3) is in IDLE")) << bridge_.message();
  EXPECT_FALSE(contains(bridge_.message(), "node 2")) << bridge_.message();
}

TEST_F(BridgeByHandTest, ArmingFramesAreRepeatedToAxesNotYetInClosedLoop) {
  bridge_.start(now_);
  bridge_can_.clearSent();
  std::vector<CanFrame> sent;
  for (int i = 0; i < 202; ++i) {  // +0 .. +201 ms: the repeat is due after 200 ms
    sendHeartbeat(1, AxisState::ClosedLoopControl);
    const std::vector<CanFrame> frames = tick();
    sent.insert(sent.end(), frames.begin(), frames.end());
  }
  EXPECT_EQ(framesOf(sent, 1, odrive::Cmd::SetAxisState).size(), 0u) << "node 1 is in closed loop";
  EXPECT_EQ(framesOf(sent, 2, odrive::Cmd::SetAxisState).size(), 1u);
  EXPECT_EQ(framesOf(sent, 3, odrive::Cmd::SetControllerMode).size(), 1u);
}

}  // namespace
}  // namespace arm::test
