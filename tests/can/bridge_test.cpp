// arm::BridgeNode's start-up, mapping, watchdogs, faults and recovery (the fixture: bridge_fixture.hpp).
#include "bridge_fixture.hpp"

namespace arm::test {
namespace {

// ---- start-up -----------------------------------------------------------------------------------------------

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
  two_joints.num_joints = 2;
  two_joints.torque = {1.0, 1.0};
  ASSERT_TRUE(command_publisher_.publish(two_joints));
  expectNothingSentFor("num_joints 2");

  arm::joint_command_t nan_command;
  nan_command.utime = 0;
  nan_command.state_seq = -1;
  nan_command.seq = 2;
  nan_command.num_joints = 3;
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
  good.num_joints = 3;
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
  const int64_t motion_before = bridge_.axis(1).last_motion_ns;
  const int64_t heartbeat_before = bridge_.axis(1).last_heartbeat_ns;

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
  EXPECT_EQ(bridge_.axis(1).last_motion_ns, motion_before);
  EXPECT_EQ(bridge_.axis(1).last_heartbeat_ns, heartbeat_before);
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
