// arm::BridgeNode's faults and recovery: axis errors, CAN error frames, explicit re-arming and disarming, and
// malformed frames that change nothing (the fixture: bridge_fixture.hpp).
#include "bridge_fixture.hpp"

namespace arm::test {
namespace {

// ---- errors reported by a drive or by the controller ---------------------------------------------------------

TEST_F(BridgeTest, AnAxisErrorInAHeartbeatFaultsWithTheDecodedReason) {
  armWithEmulator();
  command_ = JointVector{0.1, 0.1, 0.1};
  run(10);
  // Node 2's heartbeat: DRV_FAULT (0x20) while in closed loop.
  ASSERT_TRUE(drive_can_.send(odrive::encodeHeartbeat(2, {odrive::error::kDrvFault, AxisState::ClosedLoopControl, 0, false})));
  bridge_.receiveFrames(now_);
  bridge_.onTick(now_);
  EXPECT_EQ(bridge_.state(), BridgeState::Fault);
  EXPECT_TRUE(contains(bridge_.message(), "node 2 (joint 2) reports axis error DRV_FAULT")) << bridge_.message();
  const arm::bridge_status_t s = status();
  EXPECT_EQ(s.state, "fault");
  EXPECT_EQ(s.axis_error[1], 0x20);
  EXPECT_EQ(s.axis_error_text[1], "DRV_FAULT");
  EXPECT_TRUE(contains(s.message, "DRV_FAULT")) << s.message;
}

// The drive's own backstop (docs/can-bridge.md, "The drives' speed limit"): pushed past 1.8 times the arm's 4 rad/s,
// the emulated ODrive disarms itself, and the bridge stops every axis naming the error.
TEST_F(BridgeTest, ADriveFasterThanItsVelocityLimitDisarmsItselfAndTheBridgeFaultsNamingIt) {
  armWithEmulator();
  command_ = JointVector{0.0, 0.0, 0.0};
  run(10);
  ASSERT_EQ(bridge_.state(), BridgeState::Armed);
  plant_.velocity_rad_s[0] = 7.5;  // struck, or falling: above 7.2 rad/s
  for (int i = 0; i < 150 && bridge_.state() == BridgeState::Armed; ++i) tick();
  EXPECT_EQ(bridge_.state(), BridgeState::Fault);
  EXPECT_TRUE(contains(bridge_.message(), "node 1 (joint 1) reports axis error VELOCITY_LIMIT_VIOLATION"))
      << bridge_.message();
  EXPECT_EQ(drives_.axis(0).state, AxisState::Idle);
}

TEST_F(BridgeTest, AnErrorStatusAnswerAlsoFaults) {
  armWithEmulator();
  // Node 3 answers a Get_Error: active errors MOTOR_OVER_TEMP (0x2000), disarm reason 0.
  ASSERT_TRUE(drive_can_.send(odrive::encodeErrorStatus(3, {odrive::error::kMotorOverTemp, 0})));
  bridge_.receiveFrames(now_);
  bridge_.onTick(now_);
  EXPECT_EQ(bridge_.state(), BridgeState::Fault);
  EXPECT_TRUE(contains(bridge_.message(), "node 3 (joint 3) reports axis error MOTOR_OVER_TEMP")) << bridge_.message();
}

TEST_F(BridgeTest, AnAxisThatLeavesClosedLoopFaults) {
  armWithEmulator();
  command_ = JointVector{0.0, 0.0, 0.0};
  run(5);
  // Someone else's Set_Axis_State(IDLE) reaches node 1; its next heartbeat says IDLE.
  ASSERT_TRUE(other_host_.send(odrive::encodeSetAxisState(1, AxisState::Idle)));
  for (int i = 0; i < 150 && bridge_.state() == BridgeState::Armed; ++i) tick();
  EXPECT_EQ(bridge_.state(), BridgeState::Fault);
  EXPECT_TRUE(contains(bridge_.message(), "node 1 (joint 1) left closed-loop control: it reports IDLE"))
      << bridge_.message();
}

CanFrame errorFrame(uint32_t classes, uint8_t controller_byte = 0) {
  CanFrame frame;
  frame.error = true;
  frame.id = classes;
  frame.len = 8;
  frame.data[1] = controller_byte;
  return frame;
}

TEST_F(BridgeTest, BusOffFaults) {
  armWithEmulator();
  bridge_can_.inject(errorFrame(CAN_ERR_BUSOFF));
  bridge_.receiveFrames(now_);
  EXPECT_EQ(bridge_.state(), BridgeState::Fault);
  EXPECT_TRUE(contains(bridge_.message(), "CAN bus-off")) << bridge_.message();
  const arm::bridge_status_t s = status();
  EXPECT_EQ(s.error_frames, 1);
  EXPECT_EQ(s.last_error_frame, "bus-off");
  EXPECT_EQ(s.state, "fault");
}

TEST_F(BridgeTest, ANonFatalErrorFrameIsCountedAndDecodedWithoutAFault) {
  armWithEmulator();
  bridge_can_.inject(errorFrame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW));
  run(200);
  EXPECT_EQ(bridge_.state(), BridgeState::Armed) << bridge_.message();
  arm::bridge_status_t s = status();
  EXPECT_EQ(s.error_frames, 1);
  EXPECT_EQ(s.last_error_frame, "controller problem: rx buffer overflow");
  EXPECT_EQ(s.state, "armed");
  bridge_can_.inject(errorFrame(CAN_ERR_ACK));
  tick();
  s = status();
  EXPECT_EQ(s.error_frames, 2);
  EXPECT_EQ(s.last_error_frame, "no ACK on transmission (no other node on the bus?)");
  EXPECT_EQ(bridge_.state(), BridgeState::Armed);
}

// ---- explicit recovery --------------------------------------------------------------------------------------

TEST_F(BridgeTest, RecoveryIsExplicitArmClearsErrorsAndReArmsDisarmGoesIdle) {
  armWithEmulator();
  // Another host stops node 2 (Estop): its next heartbeat reports ESTOP_REQUESTED.
  ASSERT_TRUE(other_host_.send(odrive::encodeEstop(2)));
  for (int i = 0; i < 150 && bridge_.state() != BridgeState::Fault; ++i) tick();
  ASSERT_EQ(bridge_.state(), BridgeState::Fault);
  EXPECT_TRUE(contains(bridge_.message(), "node 2 (joint 2) reports axis error ESTOP_REQUESTED")) << bridge_.message();

  // A fault stays until the operator acts, even when every drive is quiet and well.
  run(1000);
  EXPECT_EQ(bridge_.state(), BridgeState::Fault);
  EXPECT_EQ(drives_.axis(1).errors, odrive::error::kEstopRequested);

  // "arm": Clear_Errors to every node (0x038, 0x058, 0x078, one byte 0), then the arming frames.
  bridge_can_.clearSent();
  publishBridgeCommand("arm");
  bridge_.handleLcm(now_);
  const std::vector<CanFrame> sent = bridge_can_.takeSent();
  ASSERT_EQ(sent.size(), 12u);
  expectFrame(sent[0], 0x038, 1, kClearNoIdentify);
  expectFrame(sent[1], 0x058, 1, kClearNoIdentify);
  expectFrame(sent[2], 0x078, 1, kClearNoIdentify);
  for (int j = 0; j < 3; ++j) {
    const auto base = static_cast<uint32_t>((j + 1) << 5);
    const auto k = static_cast<size_t>(3 + 3 * j);
    expectFrame(sent[k + 0], base | 0x0B, 8, kTorquePassthrough);
    expectFrame(sent[k + 1], base | 0x0E, 4, kZeroTorque);
    expectFrame(sent[k + 2], base | 0x07, 4, kClosedLoopRequest);
  }
  EXPECT_EQ(bridge_.state(), BridgeState::Arming);
  for (int i = 0; i < 300 && bridge_.state() != BridgeState::Armed; ++i) tick();
  ASSERT_EQ(bridge_.state(), BridgeState::Armed) << bridge_.message();
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_EQ(drives_.axis(j).errors, 0u);
    EXPECT_EQ(drives_.axis(j).state, AxisState::ClosedLoopControl);
  }
  command_ = JointVector{0.1, 0.1, 0.1};
  run(300);
  EXPECT_EQ(bridge_.state(), BridgeState::Armed) << bridge_.message();

  // "disarm": zero torque and IDLE to every node.
  command_.reset();
  bridge_can_.clearSent();
  publishBridgeCommand("disarm");
  bridge_.handleLcm(now_);
  const std::vector<CanFrame> disarm = bridge_can_.takeSent();
  EXPECT_EQ(bridge_.state(), BridgeState::Idle);
  EXPECT_EQ(bridge_.message(), "disarmed by the operator");
  for (uint8_t node = 1; node <= 3; ++node) {
    const auto torque = framesOf(disarm, node, odrive::Cmd::SetInputTorque);
    const auto idle = framesOf(disarm, node, odrive::Cmd::SetAxisState);
    ASSERT_EQ(torque.size(), 1u);
    ASSERT_EQ(idle.size(), 1u);
    expectFrame(torque[0], odrive::frameId(node, odrive::Cmd::SetInputTorque), 4, kZeroTorque);
    expectFrame(idle[0], odrive::frameId(node, odrive::Cmd::SetAxisState), 4, kIdleRequest);
  }
  tick();
  for (int j = 0; j < kNumJoints; ++j) EXPECT_EQ(drives_.axis(j).state, AxisState::Idle);
  EXPECT_EQ(status().state, "idle");
}

TEST_F(BridgeTest, ArmAfterBusOffReArms) {
  armWithEmulator();
  bridge_can_.inject(errorFrame(CAN_ERR_BUSOFF));
  run(50);
  ASSERT_EQ(bridge_.state(), BridgeState::Fault);
  publishBridgeCommand("arm");
  bridge_.handleLcm(now_);
  for (int i = 0; i < 300 && bridge_.state() != BridgeState::Armed; ++i) tick();
  EXPECT_EQ(bridge_.state(), BridgeState::Armed) << bridge_.message();
}

// ---- malformed frames ---------------------------------------------------------------------------------------

TEST_F(BridgeTest, MalformedFramesFromOurNodesAreCountedAndChangeNothing) {
  armWithEmulator();
  command_ = JointVector{0.0, 0.0, 0.0};
  run(10);
  const double position_before = bridge_.axis(1).position_turns;
  const int64_t motion_before = bridge_.axis(1).encoder.armedAtNs();
  const int64_t heartbeat_before = bridge_.axis(1).heartbeat.armedAtNs();

  // A 3-byte encoder estimate from node 2 (0x049), a 2-byte heartbeat from node 2 (0x041), a NaN position.
  CanFrame short_estimate;
  short_estimate.id = 0x049;
  short_estimate.len = 3;
  short_estimate.data = {0x00, 0x00, 0x80};
  CanFrame short_heartbeat;
  short_heartbeat.id = 0x041;
  short_heartbeat.len = 2;
  short_heartbeat.data = {0x20, 0x00};  // would read as DRV_FAULT if it were decoded
  const CanFrame nan_estimate =
      odrive::encodeEncoderEstimates(2, {std::numeric_limits<float>::quiet_NaN(), 0.0f});
  // Not ours: a short frame from node 9, and our own host commands echoed by another host.
  CanFrame stranger = short_estimate;
  stranger.id = odrive::frameId(9, odrive::Cmd::GetEncoderEstimates);
  for (const CanFrame& frame : {short_estimate, short_heartbeat, nan_estimate, stranger,
                                odrive::encodeSetInputTorque(2, 1.0f)}) {
    bridge_can_.inject(frame);
  }
  bridge_.receiveFrames(now_);
  EXPECT_EQ(bridge_.axis(1).position_turns, position_before);
  EXPECT_EQ(bridge_.axis(1).encoder.armedAtNs(), motion_before);
  EXPECT_EQ(bridge_.axis(1).heartbeat.armedAtNs(), heartbeat_before);
  EXPECT_EQ(bridge_.axis(1).errors, 0u);
  bridge_.onTick(now_);
  EXPECT_EQ(bridge_.state(), BridgeState::Armed) << bridge_.message();
  now_ += kMs;
  run(100);
  EXPECT_EQ(bridge_.state(), BridgeState::Armed) << bridge_.message();
  const arm::bridge_status_t s = status();
  EXPECT_EQ(s.malformed_frames, 3);
  EXPECT_EQ(s.error_frames, 0);
}

}  // namespace
}  // namespace arm::test
