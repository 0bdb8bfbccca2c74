// arm::OdriveEmulator (arm-plant --can) alone on a fake bus: the test plays the host with the codec.
// Frame ids and bytes are worked out by hand: id = node << 5 | cmd, little-endian payloads.
#include "odrive_emulator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "arm_can/odrive_cansimple.hpp"
#include "fake_can_bus.hpp"

namespace arm {
namespace {

namespace odrive = can::odrive;
using can::CanFrame;
using can::testing::FakeCanEndpoint;
using can::testing::FakeCanNetwork;
using odrive::AxisState;

constexpr int64_t kMs = 1'000'000;
constexpr double kPi = std::numbers::pi;

class DriveEmulatorTest : public ::testing::Test {
 protected:
  explicit DriveEmulatorTest(const std::string& toml = "")
      : config_(parseConfig(toml, "odrive_emulator_test.toml")),
        host_(network_.addEndpoint("host")),
        drive_can_(network_.addEndpoint("drives")),
        drives_(config_.plant.can, config_.can, drive_can_, config_.limits.velocity_max_rad_s) {}

  // The host sends a frame; the emulator handles everything waiting at time now_.
  void hostSends(const CanFrame& frame) {
    ASSERT_TRUE(host_.send(frame));
    deliver();
  }
  void deliver() {
    CanFrame frame;
    while (drive_can_.receive(frame)) drives_.onFrame(frame, now_);
  }
  void armTorqueMode(uint8_t node) {
    hostSends(odrive::encodeSetControllerMode(node, odrive::ControlMode::TorqueControl, odrive::InputMode::Passthrough));
    hostSends(odrive::encodeSetInputTorque(node, 0.0f));
    hostSends(odrive::encodeSetAxisState(node, AxisState::ClosedLoopControl));
  }
  // Everything the emulator sent since the last call, as the host receives it.
  std::vector<CanFrame> hostReceives() {
    std::vector<CanFrame> frames;
    CanFrame frame;
    while (host_.receive(frame)) frames.push_back(frame);
    return frames;
  }
  std::optional<odrive::Heartbeat> heartbeatOf(uint8_t node) {
    drives_.sendHeartbeats();
    std::optional<odrive::Heartbeat> found;
    for (const CanFrame& frame : hostReceives()) {
      if (frame.id == odrive::frameId(node, odrive::Cmd::Heartbeat)) found = odrive::decodeHeartbeat(frame);
    }
    return found;
  }

  SystemConfig config_;
  FakeCanNetwork network_;
  FakeCanEndpoint& host_;
  FakeCanEndpoint& drive_can_;
  OdriveEmulator drives_;
  int64_t now_ = 10 * 1'000'000'000LL;
};

TEST_F(DriveEmulatorTest, StartsIdleInPositionControlWithoutErrors) {
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_EQ(drives_.axis(j).state, AxisState::Idle);
    EXPECT_EQ(drives_.axis(j).control_mode, odrive::ControlMode::PositionControl);
    EXPECT_EQ(drives_.axis(j).errors, 0u);
    EXPECT_EQ(drives_.axis(j).mapping.node_id, j + 1);
  }
  // A heartbeat of node 1 while idle: 0x021, axis error 0, state IDLE (1): 00 00 00 00 01 00 00 00.
  drives_.sendHeartbeats();
  const std::vector<CanFrame> frames = hostReceives();
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[0].id, 0x021u);
  EXPECT_EQ(frames[1].id, 0x041u);
  EXPECT_EQ(frames[2].id, 0x061u);
  EXPECT_EQ(frames[0].len, 8);
  EXPECT_EQ(frames[0].data, (std::array<uint8_t, 8>{0, 0, 0, 0, 0x01, 0, 0, 0}));
}

TEST_F(DriveEmulatorTest, IgnoresTorqueUnlessClosedLoopAndTorqueControl) {
  // Idle: a torque request does nothing.
  hostSends(odrive::encodeSetInputTorque(1, 2.0f));
  EXPECT_EQ(drives_.update(now_)[0], 0.0);

  // Closed loop, but still in ODrive's default position control: torque still does nothing.
  hostSends(odrive::encodeSetAxisState(1, AxisState::ClosedLoopControl));
  ASSERT_EQ(drives_.axis(0).state, AxisState::ClosedLoopControl);
  hostSends(odrive::encodeSetInputTorque(1, 2.0f));
  EXPECT_EQ(drives_.update(now_)[0], 0.0);

  // Torque control but idle: nothing either.
  hostSends(odrive::encodeSetAxisState(1, AxisState::Idle));
  hostSends(odrive::encodeSetControllerMode(1, odrive::ControlMode::TorqueControl, odrive::InputMode::Passthrough));
  ASSERT_EQ(drives_.axis(0).control_mode, odrive::ControlMode::TorqueControl);
  hostSends(odrive::encodeSetInputTorque(1, 2.0f));
  EXPECT_EQ(drives_.update(now_)[0], 0.0);

  // Closed loop and torque control: the torque is applied (gear 1, direction +1).
  hostSends(odrive::encodeSetAxisState(1, AxisState::ClosedLoopControl));
  EXPECT_EQ(drives_.update(now_)[0], 0.0) << "a torque sent before arming is not applied after it";
  hostSends(odrive::encodeSetInputTorque(1, 2.0f));
  const JointVector torque = drives_.update(now_);
  EXPECT_DOUBLE_EQ(torque[0], 2.0);
  EXPECT_EQ(torque[1], 0.0);
  EXPECT_EQ(torque[2], 0.0);

  // Any other requested state disarms.
  hostSends(odrive::encodeSetAxisState(1, AxisState::Idle));
  EXPECT_EQ(drives_.axis(0).state, AxisState::Idle);
  EXPECT_EQ(drives_.update(now_)[0], 0.0);
}

TEST_F(DriveEmulatorTest, TorqueFramesForOtherNodesAreNotApplied) {
  armTorqueMode(1);
  hostSends(odrive::encodeSetInputTorque(9, 3.0f));  // nobody's node
  hostSends(odrive::encodeSetInputTorque(2, 3.0f));  // node 2 is idle
  const JointVector torque = drives_.update(now_);
  EXPECT_EQ(torque[0], 0.0);
  EXPECT_EQ(torque[1], 0.0);
}

TEST_F(DriveEmulatorTest, ClosedLoopIsRefusedWhileAnErrorIsLatched) {
  hostSends(odrive::encodeEstop(2));
  ASSERT_EQ(drives_.axis(1).errors, odrive::error::kEstopRequested);
  hostSends(odrive::encodeSetAxisState(2, AxisState::ClosedLoopControl));
  EXPECT_EQ(drives_.axis(1).state, AxisState::Idle) << "ODrive refuses to arm with an error latched";
  hostSends(odrive::encodeClearErrors(2));
  EXPECT_EQ(drives_.axis(1).errors, 0u);
  hostSends(odrive::encodeSetAxisState(2, AxisState::ClosedLoopControl));
  EXPECT_EQ(drives_.axis(1).state, AxisState::ClosedLoopControl);
}

TEST_F(DriveEmulatorTest, WatchdogDisarmsAClosedLoopAxisWhenTheHostGoesSilent) {
  ASSERT_EQ(config_.plant.can.watchdog_timeout_ms, 100.0);
  armTorqueMode(1);  // fed at now_
  const int64_t fed = now_;
  hostSends(odrive::encodeSetInputTorque(1, 1.0f));
  EXPECT_DOUBLE_EQ(drives_.update(fed + 100 * kMs)[0], 1.0) << "exactly the timeout is not yet expired";
  EXPECT_EQ(drives_.axis(0).state, AxisState::ClosedLoopControl);

  const JointVector torque = drives_.update(fed + 100 * kMs + 1);
  EXPECT_EQ(torque[0], 0.0);
  EXPECT_EQ(drives_.axis(0).state, AxisState::Idle);
  EXPECT_EQ(drives_.axis(0).errors, odrive::error::kWatchdogTimerExpired);
  EXPECT_EQ(drives_.axis(0).disarm_reason, odrive::error::kWatchdogTimerExpired);

  // The next heartbeat says so: 0x021, error 0x01000000, state IDLE: 00 00 00 01 01 00 00 00.
  drives_.sendHeartbeats();
  const std::vector<CanFrame> frames = hostReceives();
  ASSERT_FALSE(frames.empty());
  EXPECT_EQ(frames[0].id, 0x021u);
  EXPECT_EQ(frames[0].data, (std::array<uint8_t, 8>{0x00, 0x00, 0x00, 0x01, 0x01, 0x00, 0x00, 0x00}));
  EXPECT_EQ(odrive::describeErrors(odrive::decodeHeartbeat(frames[0])->axis_error), "WATCHDOG_TIMER_EXPIRED");
  // Node 2 never left IDLE: its watchdog does not run.
  EXPECT_EQ(drives_.axis(1).errors, 0u);
}

TEST_F(DriveEmulatorTest, EveryFrameToTheAxisFeedsTheWatchdogButOthersDoNot) {
  armTorqueMode(1);
  now_ += 90 * kMs;
  hostSends(odrive::encodeSetInputTorque(1, 0.0f));  // fed at +90 ms
  now_ += 5 * kMs;
  hostSends(odrive::encodeSetInputTorque(2, 0.0f));                   // another node's frame
  hostSends(odrive::encodeHeartbeat(1, {0, AxisState::Idle, 0, false}));  // node 1's own kind of frame, from elsewhere
  hostSends(odrive::encodeEncoderEstimates(1, {1.0f, 0.0f}));
  EXPECT_EQ(drives_.update(now_ - 5 * kMs + 100 * kMs)[0], 0.0);
  EXPECT_EQ(drives_.axis(0).state, AxisState::ClosedLoopControl) << "fed at +90 ms, checked at +190 ms";
  drives_.update(now_ - 5 * kMs + 100 * kMs + 1);
  EXPECT_EQ(drives_.axis(0).state, AxisState::Idle) << "only frames addressed to node 1 as commands feed it";
  EXPECT_EQ(drives_.axis(0).errors, odrive::error::kWatchdogTimerExpired);
}

TEST_F(DriveEmulatorTest, EstopDisarmsWithEstopRequested) {
  armTorqueMode(3);
  hostSends(odrive::encodeSetInputTorque(3, 4.0f));
  ASSERT_DOUBLE_EQ(drives_.update(now_)[2], 4.0);
  hostSends(odrive::encodeEstop(3));  // 0x062, no data
  EXPECT_EQ(drives_.axis(2).state, AxisState::Idle);
  EXPECT_EQ(drives_.axis(2).errors, odrive::error::kEstopRequested);
  EXPECT_EQ(drives_.update(now_)[2], 0.0);
  const auto heartbeat = heartbeatOf(3);
  ASSERT_TRUE(heartbeat);
  EXPECT_EQ(heartbeat->axis_error, 0x02000000u);
  EXPECT_EQ(heartbeat->axis_state, AxisState::Idle);
}

TEST_F(DriveEmulatorTest, ClearErrorsClearsTheErrorAndTheDisarmReason) {
  hostSends(odrive::encodeEstop(1));
  ASSERT_NE(drives_.axis(0).errors, 0u);
  hostSends(odrive::encodeClearErrors(1));
  EXPECT_EQ(drives_.axis(0).errors, 0u);
  EXPECT_EQ(drives_.axis(0).disarm_reason, 0u);
  const auto heartbeat = heartbeatOf(1);
  ASSERT_TRUE(heartbeat);
  EXPECT_EQ(heartbeat->axis_error, 0u);
}

TEST_F(DriveEmulatorTest, GetErrorRtrIsAnsweredWithTheErrorStatus) {
  armTorqueMode(2);
  drives_.update(now_ + 101 * kMs);  // watchdog expires
  ASSERT_EQ(drives_.axis(1).errors, odrive::error::kWatchdogTimerExpired);
  hostReceives();
  hostSends(odrive::encodeGetErrorRequest(2));  // 0x043 RTR
  const std::vector<CanFrame> frames = hostReceives();
  ASSERT_EQ(frames.size(), 1u);
  // 0x043, len 8: Active_Errors 0x01000000, Disarm_Reason 0x01000000.
  EXPECT_EQ(frames[0].id, 0x043u);
  EXPECT_FALSE(frames[0].rtr);
  EXPECT_EQ(frames[0].len, 8);
  EXPECT_EQ(frames[0].data, (std::array<uint8_t, 8>{0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x01}));

  // After Clear_Errors the answer is all zero.
  hostSends(odrive::encodeClearErrors(2));
  hostSends(odrive::encodeGetErrorRequest(2));
  const std::vector<CanFrame> cleared = hostReceives();
  ASSERT_EQ(cleared.size(), 1u);
  EXPECT_EQ(cleared[0].data, (std::array<uint8_t, 8>{}));
  // A Get_Error data frame (another drive's answer, not a request) is not answered.
  hostSends(odrive::encodeErrorStatus(2, {0, 0}));
  EXPECT_TRUE(hostReceives().empty());
}

class DriveEmulatorMappingTest : public DriveEmulatorTest {
 protected:
  DriveEmulatorMappingTest()
      : DriveEmulatorTest(
            "[can]\n"
            "gear_ratios = [10.0, 1.0, 48.0]\n"
            "directions = [-1, 1, 1]\n"
            "zero_offsets_turns = [0.25, 0.0, 0.0]\n") {}
};

TEST_F(DriveEmulatorMappingTest, EncoderEstimatesCarryTheMotorSideOfTheJointState) {
  JointState state;
  state.position_rad = {kPi / 2.0, kPi, -kPi / 2.0};
  state.velocity_rad_s = {2.0 * kPi, -kPi, kPi};
  drives_.sendEncoderEstimates(state);
  const std::vector<CanFrame> frames = hostReceives();
  ASSERT_EQ(frames.size(), 3u);
  // Joint 1: gear 10, direction -1, offset 0.25: pos = 0.25 - 10 * 0.25 = -2.25 turns = 0xC0100000,
  // vel = -10 * 1 = -10 turns/s = 0xC1200000. Frame 0x029, little-endian.
  EXPECT_EQ(frames[0].id, 0x029u);
  EXPECT_EQ(frames[0].len, 8);
  EXPECT_EQ(frames[0].data, (std::array<uint8_t, 8>{0x00, 0x00, 0x10, 0xC0, 0x00, 0x00, 0x20, 0xC1}));
  // Joint 2: direct drive: pi rad = 0.5 turn = 0x3F000000; -pi rad/s = -0.5 turn/s = 0xBF000000.
  EXPECT_EQ(frames[1].id, 0x049u);
  EXPECT_EQ(frames[1].data, (std::array<uint8_t, 8>{0x00, 0x00, 0x00, 0x3F, 0x00, 0x00, 0x00, 0xBF}));
  // Joint 3: gear 48: -pi/2 = -12 turns = 0xC1400000; pi rad/s = 24 turns/s = 0x41C00000.
  EXPECT_EQ(frames[2].id, 0x069u);
  EXPECT_EQ(frames[2].data, (std::array<uint8_t, 8>{0x00, 0x00, 0x40, 0xC1, 0x00, 0x00, 0xC0, 0x41}));
}

TEST_F(DriveEmulatorMappingTest, AppliedTorqueIsTheJointSideOfTheMotorTorque) {
  armTorqueMode(1);
  armTorqueMode(3);
  hostSends(odrive::encodeSetInputTorque(1, 0.5f));   // gear 10, direction -1: -5 N m at the joint
  hostSends(odrive::encodeSetInputTorque(3, -0.25f));  // gear 48: -12 N m
  const JointVector torque = drives_.update(now_);
  EXPECT_DOUBLE_EQ(torque[0], -5.0);
  EXPECT_EQ(torque[1], 0.0);
  EXPECT_DOUBLE_EQ(torque[2], -12.0);
}

// vel_limit is 1.5 times the arm's 4 rad/s at the motor (gear 10: 9.55 turn/s), the overspeed error 1.2 times that:
// 7.2 rad/s at the joint, whichever way it turns and whatever the direction of its motor.
TEST_F(DriveEmulatorMappingTest, AnAxisInClosedLoopPastItsVelocityLimitDisarmsWithVelocityLimitViolation) {
  ASSERT_EQ(config_.limits.velocity_max_rad_s[0], 4.0);
  EXPECT_NEAR(drives_.axis(0).overspeed_turns_s, 1.2 * 1.5 * 4.0 * 10.0 / (2.0 * kPi), 1e-12) << "11.459 turn/s";
  EXPECT_NEAR(drives_.axis(1).overspeed_turns_s, 1.2 * 1.5 * 4.0 / (2.0 * kPi), 1e-12) << "direct drive";
  armTorqueMode(1);
  armTorqueMode(2);
  hostSends(odrive::encodeSetInputTorque(1, 0.5f));
  JointState state;
  state.velocity_rad_s = {-7.19, 7.19, 100.0};  // joint 3's axis is IDLE: its controller, and the check, do not run
  drives_.stepped(state);
  EXPECT_EQ(drives_.axis(0).state, AxisState::ClosedLoopControl);
  EXPECT_EQ(drives_.axis(1).state, AxisState::ClosedLoopControl);
  EXPECT_EQ(drives_.axis(2).errors, 0u);
  state.velocity_rad_s = {-7.21, 7.19, 0.0};
  drives_.stepped(state);
  EXPECT_EQ(drives_.axis(0).state, AxisState::Idle);
  EXPECT_EQ(drives_.axis(0).errors, odrive::error::kVelocityLimitViolation);
  EXPECT_EQ(drives_.update(now_)[0], 0.0) << "disarmed: no torque";
  EXPECT_EQ(drives_.axis(1).state, AxisState::ClosedLoopControl);
  EXPECT_EQ(odrive::describeErrors(heartbeatOf(1)->axis_error), "VELOCITY_LIMIT_VIOLATION");
  hostSends(odrive::encodeSetAxisState(1, AxisState::ClosedLoopControl));
  EXPECT_EQ(drives_.axis(0).state, AxisState::Idle) << "latched until the host clears it";
}

class DriveEmulatorNoOverspeedTest : public DriveEmulatorTest {
 protected:
  DriveEmulatorNoOverspeedTest() : DriveEmulatorTest("[plant.can]\nvel_limit_tolerance = 0.0\n") {}
};

TEST_F(DriveEmulatorNoOverspeedTest, AVelocityLimitToleranceOfZeroTurnsTheOverspeedErrorOff) {
  armTorqueMode(1);
  JointState state;
  state.velocity_rad_s = {1000.0, 0.0, 0.0};
  drives_.stepped(state);
  EXPECT_EQ(drives_.axis(0).state, AxisState::ClosedLoopControl);
}

TEST_F(DriveEmulatorTest, ASilencedAxisSendsNothingAndHearsNothing) {
  armTorqueMode(1);
  armTorqueMode(2);
  drives_.silence(1);  // joint 2 = node 2
  const int64_t received_before = drives_.framesReceived();
  hostSends(odrive::encodeSetInputTorque(2, 1.0f));
  hostSends(odrive::encodeGetErrorRequest(2));
  EXPECT_EQ(drives_.framesReceived(), received_before);
  JointState state;
  drives_.sendEncoderEstimates(state);
  drives_.sendHeartbeats();
  const std::vector<CanFrame> frames = hostReceives();
  ASSERT_EQ(frames.size(), 4u) << "estimates and heartbeats of nodes 1 and 3 only";
  for (const CanFrame& frame : frames) EXPECT_NE(odrive::nodeOf(frame.id), 2) << std::hex << frame.id;
  EXPECT_EQ(drives_.update(now_)[1], 0.0) << "a silent driver applies no torque";
  // It does not hear the host, so its watchdog runs out.
  drives_.update(now_ + 101 * kMs);
  EXPECT_EQ(drives_.axis(1).state, AxisState::Idle);
  EXPECT_EQ(drives_.axis(1).errors, odrive::error::kWatchdogTimerExpired);
}

TEST_F(DriveEmulatorTest, SendFailuresAreCounted) {
  network_.setDown(true);
  drives_.sendHeartbeats();
  EXPECT_EQ(drives_.sendFailures(), 3);
  EXPECT_EQ(drives_.framesSent(), 0);
  network_.setDown(false);
  drives_.sendHeartbeats();
  EXPECT_EQ(drives_.framesSent(), 3);
  EXPECT_EQ(host_.pending(), 3u);
}

TEST_F(DriveEmulatorTest, ErrorFramesAreIgnored) {
  CanFrame error;
  error.error = true;
  error.id = 0x40;  // CAN_ERR_BUSOFF; also looks like node 2 if read as an id
  error.len = 8;
  drive_can_.inject(error);
  deliver();
  EXPECT_EQ(drives_.framesReceived(), 0);
}

}  // namespace
}  // namespace arm
