// arm::BridgeNode speaking MIT mode in-process (bridge_chain.hpp): LCM over "memq://", CAN over a fake bus, and on the other endpoint
// the plant's MIT drive emulator (arm::MitEmulator) stepping the seed model. Time is a number the test advances
// (1 ms per tick); nothing sleeps. Each tick: the drives hear the bus and answer, then the bridge takes the
// answers (a state), the test's controller answers the state, and the bridge's tick polls every axis.
#pragma once
#include <arm/bridge_status_t.hpp>
#include <arm/joint_command_t.hpp>
#include <arm/joint_state_t.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <optional>
#include <utility>
#include <string>
#include <vector>

#include "arm_can/mit_mode.hpp"
#include "arm_lcm/message_conversions.hpp"
#include "arm_math/seed_model.hpp"
#include "bridge_chain.hpp"
#include "mit_emulator.hpp"

namespace arm::test {

inline constexpr int64_t kMitMs = 1'000'000;
inline const char* const kMitConfig = "[can]\nprotocol = \"mit\"\n";

// The frames of `frames` sent to one motor (MIT: a motor's commands go to its own id).
inline std::vector<can::CanFrame> framesTo(const std::vector<can::CanFrame>& frames, uint32_t motor) {
  std::vector<can::CanFrame> out;
  std::copy_if(frames.begin(), frames.end(), std::back_inserter(out),
               [&](const can::CanFrame& f) { return f.id == motor; });
  return out;
}

class MitBridgeTest : public ::testing::Test {
 protected:
  explicit MitBridgeTest(const std::string& toml = kMitConfig)
      : chain_(parseConfig(toml, "mit_bridge_test.toml")),
        drives_(config_.plant.can, config_.can, drive_can_),
        model_(config_.dynamics.seed),
        command_publisher_(lcm_, channels_.command) {}

  can::mit::Ranges ranges(int joint) const {
    const MitConfig& m = config_.can.mit;
    return {m.position_rad[joint], m.velocity_rad_s[joint], m.torque_Nm[joint], m.kp_max[joint], m.kd_max[joint]};
  }

  // One 1 ms tick; returns the frames the bridge sent in it.
  std::vector<can::CanFrame> tick() {
    can::CanFrame frame;
    while (drive_can_.receive(frame)) drives_.onFrame(frame, now_);
    drives_.sendAnswers(plant_);
    const ActuatorCommand actuation = drives_.actuation(now_);
    model_.step(plant_, actuation.effortAt(plant_.position_rad, plant_.velocity_rad_s));
    chain_.bridgeStep(now_, [this] {
      if (command_ && state_ && state_->seq != answered_seq_) {
        answered_seq_ = state_->seq;
        publish(*command_, state_->seq);
      }
    });
    now_ += kMitMs;
    return bridge_can_.takeSent();
  }
  void run(int ms) {
    for (int i = 0; i < ms; ++i) tick();
  }
  void publish(const ActuatorCommand& c, int64_t state_seq) {
    ASSERT_TRUE(command_publisher_.publish(commandMessage(++command_seq_, state_seq, c)));
  }
  // The test's controller answers every state with `c` for a few ticks; what the next tick sends motors 1 and 2,
  // decoded with their ranges (a frame that does not decode fails the test with bad_optional_access).
  std::pair<can::mit::Command, can::mit::Command> sentToMotors1And2(const ActuatorCommand& c) {
    command_ = c;
    run(3);
    const std::vector<can::CanFrame> sent = tick();
    return {can::mit::decodeCommand(framesTo(sent, 1).at(0), ranges(0)).value(),
            can::mit::decodeCommand(framesTo(sent, 2).at(0), ranges(1)).value()};
  }
  void armAndWait() {
    bridge_.arm(now_);
    for (int i = 0; i < 50 && bridge_.state() != BridgeState::Armed; ++i) tick();
    ASSERT_EQ(bridge_.state(), BridgeState::Armed) << bridge_.message();
  }

  BridgeChain<> chain_;
  SystemConfig& config_ = chain_.config;
  Channels& channels_ = chain_.channels;
  ManualClock& clock_ = chain_.clock;
  LcmBus& lcm_ = chain_.lcm;
  can::testing::FakeCanNetwork& network_ = chain_.can.network;
  can::testing::FakeCanEndpoint& bridge_can_ = chain_.can.bridge;
  can::testing::FakeCanEndpoint& drive_can_ = chain_.can.drives;
  BridgeNode& bridge_ = chain_.bridge;
  BridgeListener listener_{lcm_, channels_};
  MitEmulator drives_;
  SeedModel model_;
  JointState plant_;
  Publisher<arm::joint_command_t> command_publisher_;
  int64_t now_ = 1'000 * kMitMs;
  std::optional<ActuatorCommand> command_;  // the test's controller: answers every state with this
  int64_t answered_seq_ = -1;
  int64_t command_seq_ = 0;
  std::optional<arm::joint_state_t>& state_ = listener_.state;
  std::optional<arm::bridge_status_t>& status_ = listener_.status;
  int& states_received_ = listener_.states_received;
};

}  // namespace arm::test
