// arm::BridgeNode's watchdogs: stale commands give zero torque, then idle; a node that goes silent faults the
// bridge (the fixture: bridge_fixture.hpp).
#include "bridge_fixture.hpp"

namespace arm::test {
namespace {

// ---- stale commands -----------------------------------------------------------------------------------------

TEST_F(BridgeTest, StaleCommandsGiveZeroTorqueThenIdle) {
  ASSERT_EQ(config_.bridge.command_timeout_ms, 50.0);
  ASSERT_EQ(config_.bridge.idle_timeout_ms, 250.0);
  armWithEmulator();
  command_ = JointVector{0.5, 0.25, 0.1};
  run(100);
  const int64_t last_command = now_;
  tick();  // the last command is handled at last_command
  command_.reset();
  ASSERT_EQ(bridge_.state(), BridgeState::Armed);
  ASSERT_NE(bridge_.axis(0).commanded_torque_Nm, 0.0);

  // Up to command_timeout_ms after it: the command stands, nothing is sent.
  while (now_ <= last_command + 50 * kMs) {
    const std::vector<CanFrame> sent = tick();
    ASSERT_TRUE(sent.empty()) << "at +" << (now_ - kMs - last_command) / kMs << " ms";
  }
  // Beyond it: zero torque to every node, on every tick.
  while (now_ <= last_command + 250 * kMs) {
    const std::vector<CanFrame> sent = tick();
    SCOPED_TRACE("at +" + std::to_string((now_ - kMs - last_command) / kMs) + " ms");
    ASSERT_EQ(sent.size(), 3u);
    for (uint8_t node = 1; node <= 3; ++node) {
      const auto torque = framesOf(sent, node, odrive::Cmd::SetInputTorque);
      ASSERT_EQ(torque.size(), 1u);
      expectFrame(torque[0], odrive::frameId(node, odrive::Cmd::SetInputTorque), 4, kZeroTorque);
    }
    ASSERT_EQ(bridge_.state(), BridgeState::Armed);
  }
  EXPECT_EQ(bridge_.axis(0).commanded_torque_Nm, 0.0);
  EXPECT_EQ(drives_.axis(0).input_torque_Nm, 0.0);
  EXPECT_EQ(drives_.axis(0).state, AxisState::ClosedLoopControl) << "zero torque fed the watchdog";

  // Beyond idle_timeout_ms: every node to IDLE, and the bridge is idle.
  const std::vector<CanFrame> sent = tick();
  EXPECT_EQ(bridge_.state(), BridgeState::Idle);
  EXPECT_TRUE(contains(bridge_.message(), "no ARM_COMMAND for more than 250 ms")) << bridge_.message();
  for (uint8_t node = 1; node <= 3; ++node) {
    const auto idle = framesOf(sent, node, odrive::Cmd::SetAxisState);
    ASSERT_EQ(idle.size(), 1u) << "node " << int{node};
    expectFrame(idle[0], odrive::frameId(node, odrive::Cmd::SetAxisState), 4, kIdleRequest);
  }
  tick();
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_EQ(drives_.axis(j).state, AxisState::Idle);
    EXPECT_EQ(drives_.axis(j).errors, 0u) << "disarmed by request, not by its watchdog";
  }
  // Idle is quiet, and a late command does not re-arm: that takes an explicit "arm".
  command_ = JointVector{1.0, 1.0, 1.0};
  for (int i = 0; i < 20; ++i) EXPECT_TRUE(tick().empty());
  EXPECT_EQ(bridge_.state(), BridgeState::Idle);
  EXPECT_EQ(status().state, "idle");
}

// ---- a node that goes silent --------------------------------------------------------------------------------

TEST_F(BridgeTest, ANodeThatGoesSilentFaultsTheBridgeAndTheOtherAxesGoIdle) {
  ASSERT_EQ(config_.bridge.encoder_timeout_ms, 100.0);
  armWithEmulator();
  command_ = JointVector{0.2, 0.2, 0.2};
  // Silence node 2 right after a round of heartbeats, so that its newest heartbeat and its newest estimate
  // are both from the tick before.
  for (int i = 0; i < 200 && !heartbeat_sent_; ++i) tick();
  ASSERT_TRUE(heartbeat_sent_);
  const int64_t last_feedback = now_ - kMs;
  drives_.silence(1);
  // Without node 2's estimates no round completes: no ARM_STATE carries a stale position from here on.
  const int states_at_silence = states_received_;
  EXPECT_GT(states_at_silence, 0);

  while (now_ < last_feedback + 100 * kMs) {
    tick();
    ASSERT_EQ(bridge_.state(), BridgeState::Armed) << "at +" << (now_ - kMs - last_feedback) / kMs << " ms";
  }
  ASSERT_EQ(now_, last_feedback + 100 * kMs);
  ASSERT_EQ(bridge_.state(), BridgeState::Armed) << "exactly encoder_timeout_ms is not yet silent";
  tick();  // +100 ms: still fresh
  ASSERT_EQ(bridge_.state(), BridgeState::Armed);
  const std::vector<CanFrame> sent = tick();  // +101 ms
  ASSERT_EQ(bridge_.state(), BridgeState::Fault);
  EXPECT_TRUE(contains(bridge_.message(), "node 2 (joint 2) went silent: no encoder estimate for more than 100 ms"))
      << bridge_.message();

  // Every other axis gets zero torque and IDLE.
  for (uint8_t node : {uint8_t{1}, uint8_t{3}}) {
    SCOPED_TRACE("node " + std::to_string(node));
    const auto torque = framesOf(sent, node, odrive::Cmd::SetInputTorque);
    const auto idle = framesOf(sent, node, odrive::Cmd::SetAxisState);
    ASSERT_FALSE(torque.empty());
    expectFrame(torque.back(), odrive::frameId(node, odrive::Cmd::SetInputTorque), 4, kZeroTorque);
    ASSERT_EQ(idle.size(), 1u);
    expectFrame(idle[0], odrive::frameId(node, odrive::Cmd::SetAxisState), 4, kIdleRequest);
  }
  // ARM_BRIDGE_STATUS went out at once, naming the node.
  bridge_.handleLcm(now_);
  ASSERT_TRUE(status_);
  EXPECT_EQ(status_->state, "fault");
  EXPECT_TRUE(contains(status_->message, "node 2 (joint 2)")) << status_->message;
  EXPECT_GT(status_->feedback_age_us[1], 100'000);
  EXPECT_LE(status_->feedback_age_us[0], 1'000);

  // ARM_STATE stops: a stale position must not reach the controller.
  const int states_at_fault = states_received_;
  EXPECT_EQ(states_at_fault, states_at_silence);
  const std::vector<CanFrame> after = tick();
  tick();
  bridge_.handleLcm(now_);
  EXPECT_EQ(states_received_, states_at_fault) << "ARM_STATE went on with a silent node";
  EXPECT_TRUE(after.empty()) << "commands are not sent in a fault";
  for (int j : {0, 2}) {
    EXPECT_EQ(drives_.axis(j).state, AxisState::Idle);
    EXPECT_EQ(drives_.axis(j).input_torque_Nm, 0.0);
  }
}

TEST_F(BridgeByHandTest, ANodeWhoseHeartbeatsStopFaultsAfterTheHeartbeatTimeout) {
  ASSERT_EQ(config_.bridge.heartbeat_timeout_ms, 500.0);
  armByHand();
  // Estimates keep coming from every node, heartbeats from nodes 1 and 2 only.
  const int64_t last_heartbeat = now_ - kMs;
  while (now_ <= last_heartbeat + 500 * kMs) {
    for (uint8_t node = 1; node <= 3; ++node) sendEstimates(node, 0.0f, 0.0f);
    sendHeartbeat(1, AxisState::ClosedLoopControl);
    sendHeartbeat(2, AxisState::ClosedLoopControl);
    tick();
    ASSERT_EQ(bridge_.state(), BridgeState::Armed) << "at +" << (now_ - kMs - last_heartbeat) / kMs << " ms";
  }
  for (uint8_t node = 1; node <= 3; ++node) sendEstimates(node, 0.0f, 0.0f);
  sendHeartbeat(1, AxisState::ClosedLoopControl);
  sendHeartbeat(2, AxisState::ClosedLoopControl);
  const std::vector<CanFrame> sent = tick();  // +501 ms
  EXPECT_EQ(bridge_.state(), BridgeState::Fault);
  EXPECT_TRUE(contains(bridge_.message(), "node 3 (joint 3) went silent: no heartbeat for more than 500 ms"))
      << bridge_.message();
  for (uint8_t node : {uint8_t{1}, uint8_t{2}}) {
    const auto idle = framesOf(sent, node, odrive::Cmd::SetAxisState);
    ASSERT_EQ(idle.size(), 1u) << "node " << int{node};
    expectFrame(idle[0], odrive::frameId(node, odrive::Cmd::SetAxisState), 4, kIdleRequest);
  }
}

}  // namespace
}  // namespace arm::test
