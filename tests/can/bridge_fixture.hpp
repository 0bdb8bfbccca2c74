// arm::BridgeNode in-process (bridge_chain.hpp): LCM over "memq://", CAN over a fake bus. On the other endpoint the test plays
// the motor drivers, either by hand with the codec or with the plant's ODrive emulator (arm::OdriveEmulator)
// stepping the seed model. Time is a number the test advances itself (1 ms per tick); nothing sleeps and
// nothing reads the wall clock. Frame ids and bytes are worked out by hand: id = node << 5 | cmd, payloads
// little-endian, floats IEEE 754 binary32.
#pragma once
#include "bridge_chain.hpp"

#include <arm/bridge_command_t.hpp>
#include <arm/bridge_status_t.hpp>
#include <arm/joint_command_t.hpp>
#include <arm/joint_state_t.hpp>
#include <gtest/gtest.h>
#include <linux/can/error.h>

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "arm_can/odrive_cansimple.hpp"
#include "arm_lcm/message_conversions.hpp"
#include "arm_math/seed_model.hpp"
#include "odrive_emulator.hpp"
#include "fake_can_bus.hpp"

namespace arm::test {

namespace odrive = can::odrive;
using can::CanFrame;
using can::testing::FakeCanEndpoint;
using can::testing::FakeCanNetwork;
using odrive::AxisState;
using Bytes = std::array<uint8_t, 8>;

constexpr int64_t kMs = 1'000'000;
constexpr double kPi = std::numbers::pi;

inline bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

inline void expectFrame(const CanFrame& frame, uint32_t id, uint8_t len, const Bytes& data) {
  EXPECT_EQ(frame.id, id) << std::hex << "0x" << frame.id << " instead of 0x" << id;
  EXPECT_EQ(frame.len, len) << std::hex << "frame 0x" << id;
  EXPECT_FALSE(frame.rtr);
  EXPECT_FALSE(frame.error);
  EXPECT_EQ(frame.data, data) << std::hex << "frame 0x" << id;
}

// The frames of one node and command among those sent.
inline std::vector<CanFrame> framesOf(const std::vector<CanFrame>& frames, uint8_t node, odrive::Cmd cmd) {
  std::vector<CanFrame> out;
  for (const CanFrame& f : frames) {
    if (f.id == odrive::frameId(node, cmd)) out.push_back(f);
  }
  return out;
}

// Byte patterns worked out by hand.
constexpr Bytes kZeroTorque{0, 0, 0, 0, 0, 0, 0, 0};              // 0.0f
constexpr Bytes kIdleRequest{0x01, 0, 0, 0, 0, 0, 0, 0};          // AXIS_STATE_IDLE = 1, u32
constexpr Bytes kClosedLoopRequest{0x08, 0, 0, 0, 0, 0, 0, 0};    // AXIS_STATE_CLOSED_LOOP_CONTROL = 8
constexpr Bytes kTorquePassthrough{0x01, 0, 0, 0, 0x01, 0, 0, 0};  // CONTROL_MODE_TORQUE 1, INPUT_MODE_PASSTHROUGH 1
constexpr Bytes kClearNoIdentify{0, 0, 0, 0, 0, 0, 0, 0};

class BridgeTest : public ::testing::Test {
 protected:
  explicit BridgeTest(const std::string& toml = "", bool emulate = true)
      : chain_(parseConfig(toml, "bridge_test.toml")),
        other_host_(network_.addEndpoint("another host")),
        drives_(config_.plant.can, config_.can, drive_can_, config_.limits.velocity_max_rad_s),
        model_(config_.dynamics.seed),
        command_publisher_(lcm_, channels_.command),
        bridge_command_publisher_(lcm_, channels_.bridge_command),
        emulate_(emulate) {
    next_heartbeat_ns_ = now_;
  }

  // ---- the drivers' side of one tick: the emulator hears the bus, steps the seed model, reports -------------
  void drivesStep() {
    if (!emulate_) return;
    CanFrame frame;
    while (drive_can_.receive(frame)) drives_.onFrame(frame, now_);
    const JointVector torque = drives_.update(now_);
    model_.step(plant_, torque);
    drives_.stepped(plant_);
    drives_.sendEncoderEstimates(plant_);
    heartbeat_sent_ = false;
    if (now_ >= next_heartbeat_ns_) {
      next_heartbeat_ns_ += static_cast<int64_t>(std::llround(1e9 / config_.plant.can.heartbeat_rate_hz));
      drives_.sendHeartbeats();
      heartbeat_sent_ = true;
    }
  }

  // ---- the bridge's side: CAN, then LCM (with this tick's command, if any), then the tick ---------------------
  void bridgeStep() {
    // The test's controller sees the state just published and answers it, once per state as arm-controller
    // does (more answers than states is a second controller).
    chain_.bridgeStep(now_, [this] {
      if (command_ && state_ && state_->seq != answered_seq_) {
        answered_seq_ = state_->seq;
        publishCommand(*command_);
      }
    });
  }

  // One 1 ms tick of both sides; returns the frames the bridge sent in it.
  std::vector<CanFrame> tick() {
    bridge_can_.clearSent();
    drivesStep();
    bridgeStep();
    now_ += kMs;
    return bridge_can_.takeSent();
  }
  void run(int ms) {
    for (int i = 0; i < ms; ++i) tick();
  }

  void publishCommand(const JointVector& torque) { publishCommand(ActuatorCommand::pureTorque(torque)); }
  // A command answering the newest state, with drive-side impedance if it carries one.
  void publishCommand(const ActuatorCommand& c) {
    arm::joint_command_t command;
    command.utime = 0;
    command.seq = ++command_seq_;
    command.state_seq = state_ ? state_->seq : -1;
    sizeForTheArm(command);
    fill(command, c);
    ASSERT_TRUE(command_publisher_.publish(command));
  }
  void publishBridgeCommand(const std::string& action) {
    arm::bridge_command_t command;
    command.utime = ++bridge_command_utime_;  // each request is new; a repeat is tested on its own
    command.action = action;
    ASSERT_TRUE(bridge_command_publisher_.publish(command));
  }
  int64_t bridge_command_utime_ = 0;

  // Starts the bridge and runs the emulated drives until every axis is armed.
  void armWithEmulator() {
    ASSERT_TRUE(emulate_);
    bridge_.start(now_);
    for (int i = 0; i < 300 && bridge_.state() != BridgeState::Armed; ++i) tick();
    ASSERT_EQ(bridge_.state(), BridgeState::Armed) << bridge_.message();
  }

  // ---- drivers played by hand -------------------------------------------------------------------------------
  void sendHeartbeat(uint8_t node, AxisState state, uint32_t errors = 0) {
    ASSERT_TRUE(drive_can_.send(odrive::encodeHeartbeat(node, {errors, state, 0, false})));
  }
  void sendEstimates(uint8_t node, float position_turns, float velocity_turns_s) {
    ASSERT_TRUE(drive_can_.send(odrive::encodeEncoderEstimates(node, {position_turns, velocity_turns_s})));
  }
  void armByHand() {
    bridge_.start(now_);
    for (uint8_t node = 1; node <= 3; ++node) {
      sendHeartbeat(node, AxisState::ClosedLoopControl);
      sendEstimates(node, 0.0f, 0.0f);
    }
    tick();
    ASSERT_EQ(bridge_.state(), BridgeState::Armed) << bridge_.message();
  }
  // Keeps hand-played drivers fresh for one tick.
  std::vector<CanFrame> tickWithFeedback(float p1 = 0.0f, float p2 = 0.0f, float p3 = 0.0f) {
    sendEstimates(1, p1, 0.0f);
    sendEstimates(2, p2, 0.0f);
    sendEstimates(3, p3, 0.0f);
    for (uint8_t node = 1; node <= 3; ++node) sendHeartbeat(node, AxisState::ClosedLoopControl);
    return tick();
  }

  // ARM_BRIDGE_STATUS as the bridge publishes it now, decoded from the memq bus.
  arm::bridge_status_t status() {
    bridge_.publishStatus(now_);
    bridge_.handleLcm(now_);
    EXPECT_TRUE(status_.has_value());
    return status_.value_or(arm::bridge_status_t{});
  }

  BridgeChain<> chain_;
  SystemConfig& config_ = chain_.config;
  Channels& channels_ = chain_.channels;
  LcmBus& lcm_ = chain_.lcm;
  FakeCanNetwork& network_ = chain_.can.network;
  FakeCanEndpoint& bridge_can_ = chain_.can.bridge;
  FakeCanEndpoint& drive_can_ = chain_.can.drives;
  FakeCanEndpoint& other_host_;
  ManualClock& clock_ = chain_.clock;  // the bridge's utime stamps; its steps take now_ (the same origin)
  BridgeNode& bridge_ = chain_.bridge;
  BridgeListener listener_{lcm_, channels_};
  OdriveEmulator drives_;
  SeedModel model_;
  JointState plant_;
  Publisher<arm::joint_command_t> command_publisher_;
  Publisher<arm::bridge_command_t> bridge_command_publisher_;
  bool emulate_;

  int64_t now_ = 1'000'000'000;  // any origin; only differences matter
  int64_t next_heartbeat_ns_ = 0;
  bool heartbeat_sent_ = false;
  int64_t command_seq_ = 0;
  int64_t answered_seq_ = -1;
  std::optional<JointVector> command_;  // published on every tick while set

  std::optional<arm::bridge_status_t>& status_ = listener_.status;
  int& statuses_received_ = listener_.statuses_received;
  std::optional<arm::joint_state_t>& state_ = listener_.state;
  int& states_received_ = listener_.states_received;
};

class BridgeByHandTest : public BridgeTest {
 protected:
  BridgeByHandTest() : BridgeTest("", /*emulate=*/false) {}
};

}  // namespace arm::test
