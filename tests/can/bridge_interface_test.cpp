// arm::BridgeNode and its CAN interface: frames refused, the bus load, the link going down and coming back, a
// full transmit queue (the fixture: bridge_fixture.hpp).
#include "bridge_fixture.hpp"

namespace arm::test {
namespace {

// ---- counters and bus load ----------------------------------------------------------------------------------

TEST_F(BridgeTest, FramesRefusedByTheInterfaceAreCountedAsSendFailures) {
  network_.setDown(true);
  bridge_.start(now_);
  arm::bridge_status_t s = status();
  EXPECT_EQ(s.send_failures, 9);
  EXPECT_EQ(s.frames_sent, 0);
  network_.setDown(false);
  for (int i = 0; i < 600 && bridge_.state() != BridgeState::Armed; ++i) tick();
  EXPECT_EQ(bridge_.state(), BridgeState::Armed) << "the repeated arming frames got through: " << bridge_.message();
  s = status();
  EXPECT_GT(s.frames_sent, 0);
  EXPECT_GT(s.frames_received, 0);
  EXPECT_EQ(s.send_failures, 9);
}

TEST_F(BridgeTest, BusLoadMatchesTheHandComputedTraffic) {
  // The loop at 1 kHz, per ms: 3 Set_Input_Torque (4 bytes, 95 bits) sent, 3 encoder estimates (8 bytes,
  // 135 bits) received: 3 * (95 + 135) = 690 bits. Heartbeats: 3 per 100 ms of 135 bits, 30 a second:
  // 4050 bits. Over one second at 1 Mbit/s: (690 000 + 4 050) / 1e6 = 0.69405.
  armWithEmulator();
  command_ = JointVector{0.0, 0.0, 0.0};
  run(2500);  // the meter's last complete one-second window is all loop traffic
  ASSERT_EQ(bridge_.state(), BridgeState::Armed) << bridge_.message();
  const double expected = (3.0 * (95 + 135) * 1000 + 30.0 * 135) / 1e6;
  const arm::bridge_status_t s = status();
  EXPECT_NEAR(s.bus_load, expected, 0.002);
  EXPECT_DOUBLE_EQ(s.bitrate_bps, 1e6);
  EXPECT_NEAR(bridge_.busLoad(now_), expected, 0.002);
}

// ---- the CAN interface goes down and comes back (ip link set vcan0 down / up) -----------------------------------

TEST_F(BridgeTest, AnInterfaceThatGoesDownFaultsNamingItAndRecoveryWaitsForTheOperator) {
  armWithEmulator();
  command_ = JointVector{0.5, 0.5, 0.1};
  run(20);
  ASSERT_EQ(bridge_.state(), BridgeState::Armed);

  bridge_can_.setLinkDown(true);
  run(3);
  ASSERT_EQ(bridge_.state(), BridgeState::Fault);
  EXPECT_TRUE(contains(bridge_.message(), "CAN interface vcan0 is down (ENETDOWN: Network is down)"))
      << bridge_.message();
  EXPECT_TRUE(contains(bridge_.message(), "re-arm with: armctl bridge arm")) << bridge_.message();
  EXPECT_EQ(status().state, "fault");
  const size_t refused_after_fault = bridge_can_.refused();
  run(2000);  // two seconds down: nothing more is tried, and the fault stays
  EXPECT_EQ(bridge_can_.refused(), refused_after_fault) << "a downed bridge stops sending";
  EXPECT_EQ(bridge_.state(), BridgeState::Fault);

  // The link comes back: every axis is sent to IDLE at once, the state stays fault, the message says so.
  bridge_can_.setLinkDown(false);
  std::vector<CanFrame> sent = tick();
  EXPECT_EQ(bridge_.state(), BridgeState::Fault);
  EXPECT_TRUE(contains(bridge_.message(), "CAN interface vcan0 is up again after 2.0 s down; every axis sent to IDLE. "
                                          "Re-arm with: armctl bridge arm"))
      << bridge_.message();
  for (uint8_t node = 1; node <= 3; ++node) {
    const auto idle = framesOf(sent, node, odrive::Cmd::SetAxisState);
    ASSERT_EQ(idle.size(), 1u) << "node " << int{node};
    expectFrame(idle[0], odrive::frameId(node, odrive::Cmd::SetAxisState), 4, kIdleRequest);
  }
  run(1000);
  EXPECT_EQ(bridge_.state(), BridgeState::Fault) << "re-arming is the operator's decision";
  for (int j = 0; j < kNumJoints; ++j) EXPECT_EQ(drives_.axis(j).state, AxisState::Idle);

  publishBridgeCommand("arm");
  bridge_.handleLcm(now_);
  for (int i = 0; i < 300 && bridge_.state() != BridgeState::Armed; ++i) tick();
  ASSERT_EQ(bridge_.state(), BridgeState::Armed) << bridge_.message();
  sent = tick();
  const auto torque = framesOf(sent, 1, odrive::Cmd::SetInputTorque);
  ASSERT_EQ(torque.size(), 1u);
  EXPECT_EQ(odrive::decodeSetInputTorque(torque[0]), static_cast<float>(can::motorTorque(bridge_.axis(0).mapping, 0.5)))
      << "commands reach the drives again";
}

TEST_F(BridgeTest, AnInterfaceThatGoesDownWhileIdleIsReportedFromTheReceiveSide) {
  armWithEmulator();
  bridge_.disarm(now_, "disarmed by the operator");
  run(10);
  bridge_can_.setLinkDown(true);  // an idle bridge sends nothing: only the kernel's ENETDOWN on a read says so
  bridge_.receiveFrames(now_);
  EXPECT_EQ(bridge_.state(), BridgeState::Fault);
  EXPECT_TRUE(contains(bridge_.message(), "CAN interface vcan0 is down (ENETDOWN")) << bridge_.message();
}

TEST_F(BridgeTest, ArmingWhileTheInterfaceIsDownFaultsAgainWithTheSameReason) {
  armWithEmulator();
  bridge_can_.setLinkDown(true);
  run(3);
  ASSERT_EQ(bridge_.state(), BridgeState::Fault);
  publishBridgeCommand("arm");
  bridge_.handleLcm(now_);
  run(3);
  EXPECT_EQ(bridge_.state(), BridgeState::Fault);
  EXPECT_TRUE(contains(bridge_.message(), "is down (ENETDOWN")) << bridge_.message();
}

TEST_F(BridgeTest, AFullTransmitQueueIsCountedWithoutAFault) {
  armWithEmulator();
  command_ = JointVector{0.1, 0.1, 0.1};
  bridge_can_.setDown(true);  // ENOBUFS: the drives' watchdogs and heartbeats decide, not the bridge
  run(5);
  bridge_can_.setDown(false);
  run(5);
  EXPECT_EQ(bridge_.state(), BridgeState::Armed) << bridge_.message();
  EXPECT_GT(status().send_failures, 0);
}

}  // namespace
}  // namespace arm::test
