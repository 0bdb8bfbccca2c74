// The in-process chain every bridge test builds on: a real arm::BridgeNode on LCM (memq:// unless a test needs a
// real bus) and an in-process CAN bus, on a ManualClock. `Can` is the bus: FakeCanPair (fake_can_bus.hpp, which
// records what goes over it) or, where allocations are counted, tests/perf's RingCanPair; either has a `bridge`
// endpoint and a `drives` endpoint for the other side (the test's hand-played drivers, an emulator, a CanPlantNode).
// The test's time is its own number or the clock's: the bridge reads the clock only for its utime stamps.
#pragma once
#include <arm/bridge_status_t.hpp>
#include <arm/joint_command_t.hpp>
#include <arm/joint_state_t.hpp>

#include <optional>
#include <string>
#include <utility>

#include "arm_can/make_motor_protocol.hpp"
#include "arm_lcm/message_conversions.hpp"
#include "arm_loop/loop_clock.hpp"
#include "bridge_node.hpp"
#include "fake_can_bus.hpp"

namespace arm::test {

// The test's controller's ARM_COMMAND: `command`, numbered `seq`, answering state `state_seq`.
inline arm::joint_command_t commandMessage(int64_t seq, int64_t state_seq, const ActuatorCommand& command) {
  arm::joint_command_t m;
  m.utime = 1;
  m.seq = seq;
  m.state_seq = state_seq;
  sizeForTheArm(m);
  fill(m, command);
  return m;
}

// Two endpoints of one fake bus: the bridge's and the drives'. More can join through `network`.
struct FakeCanPair {
  can::testing::FakeCanNetwork network;
  can::testing::FakeCanEndpoint& bridge = network.addEndpoint("bridge");
  can::testing::FakeCanEndpoint& drives = network.addEndpoint("drives");
};

template <class Can = FakeCanPair>
struct BridgeChain {
  explicit BridgeChain(SystemConfig system_config, const std::string& lcm_url = "memq://")
      : config(std::move(system_config)),
        channels(Channels::withPrefix(config.lcm.channel_prefix)),
        lcm(lcm_url),
        bridge(config, lcm, can.bridge, can::makeMotorProtocol(config.can), nullptr, clock) {}

  // The bridge's side of one tick: the frames waiting (a state once a round is complete), the LCM waiting,
  // `answer` (the test's controller, which may publish a command), the LCM again, and the tick.
  template <class Answer>
  void bridgeStep(int64_t now_ns, Answer&& answer) {
    bridge.receiveFrames(now_ns);
    bridge.handleLcm(now_ns);
    answer();
    bridge.handleLcm(now_ns);
    bridge.onTick(now_ns);
  }
  void bridgeStep(int64_t now_ns) {
    bridgeStep(now_ns, [] {});
  }

  SystemConfig config;
  Channels channels;
  ManualClock clock;  // the bridge's utime stamps
  LcmBus lcm;
  Can can;
  BridgeNode bridge;
};

// The newest ARM_STATE and ARM_BRIDGE_STATUS the bridge published, and how many. It decodes into new messages:
// not for a test that counts allocations.
struct BridgeListener {
  BridgeListener(LcmBus& lcm, const Channels& channels) {
    lcm.subscribe(channels.bridge_status, [this](const uint8_t* data, size_t size, int64_t) {
      arm::bridge_status_t message;
      if (message.decode(data, 0, static_cast<int>(size)) == static_cast<int>(size)) {
        status = message;
        ++statuses_received;
      }
    });
    lcm.subscribe(channels.state, [this](const uint8_t* data, size_t size, int64_t) {
      arm::joint_state_t message;
      if (message.decode(data, 0, static_cast<int>(size)) == static_cast<int>(size)) {
        state = message;
        ++states_received;
      }
    });
  }

  std::optional<arm::bridge_status_t> status;
  int statuses_received = 0;
  std::optional<arm::joint_state_t> state;
  int states_received = 0;
};

}  // namespace arm::test
