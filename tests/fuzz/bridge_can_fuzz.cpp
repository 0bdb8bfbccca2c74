// A libFuzzer target for the bridge's whole CAN receive path: the input is a script of CAN frames (from the
// drives, aimed at our nodes, error frames), clock ticks, operator requests, ARM_COMMANDs and bus outages, played
// into a real arm::BridgeNode over the in-process chain (tests/can/bridge_chain.hpp: a fake bus, LCM memq://, a
// ManualClock, so that a replay stamps its states as the run that found it did).
// Every frame goes through the ODrive decoder and describeErrorFrame as in arm-bridge. After each step:
// every torque frame the bridge sent is finite and within the configured limit, a non-zero torque goes out only
// while armed, every ARM_STATE it published passes the controller's checks, every ARM_DRIVE_TORQUE armctl's, and its
// status decodes.
#include <arm/bridge_status_t.hpp>
#include <arm/drive_torque_t.hpp>
#include <arm/joint_command_t.hpp>
#include <arm/joint_state_t.hpp>
#include <linux/can.h>
#include <linux/can/error.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>

#include "arm_can/mit_mode.hpp"
#include "arm_can/odrive_cansimple.hpp"
#include "arm_lcm/drop_reporter.hpp"
#include "arm_lcm/message_checks.hpp"
#include "arm_lcm/message_conversions.hpp"
#include "arm_lcm/status_checks.hpp"
#include "bridge_chain.hpp"
#include "fuzz_check.hpp"

namespace {

using arm::can::CanFrame;
namespace odrive = arm::can::odrive;

constexpr int64_t kMs = 1'000'000;

// Reads the script; past its end every read gives zeros and done() is true.
class Script {
 public:
  Script(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  bool done() const { return pos_ >= size_; }
  uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  uint32_t u32() {
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v = v << 8 | byte();
    return v;
  }
  double f64() {
    uint64_t bits = 0;
    for (int i = 0; i < 8; ++i) bits = bits << 8 | byte();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
  void fill(CanFrame& frame) {
    const uint8_t len = byte() & 0x0F;
    frame.len = len > 8 ? 8 : len;  // as SocketCanBus delivers it
    for (uint8_t& b : frame.data) b = byte();
  }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
};

// The same script drives the bridge over ODrive CAN Simple, or with ARM_FUZZ_MIT over MIT-mode drives.
#ifdef ARM_FUZZ_MIT
constexpr bool kMit = true;
constexpr const char* kConfig = "[can]\nprotocol = \"mit\"\n";
#else
constexpr bool kMit = false;
constexpr const char* kConfig = "";
#endif

struct Harness {
  arm::test::BridgeChain<> chain{arm::parseConfig(kConfig, "fuzz.toml")};
  arm::SystemConfig& config = chain.config;
  arm::Channels& channels = chain.channels;
  arm::LcmBus& lcm = chain.lcm;
  arm::can::testing::FakeCanNetwork& network = chain.can.network;
  arm::can::testing::FakeCanEndpoint& bridge_can = chain.can.bridge;
  arm::can::testing::FakeCanEndpoint& drives = chain.can.drives;
  arm::BridgeNode& bridge = chain.bridge;
  arm::Publisher<arm::joint_command_t> commands{lcm, channels.command};
  arm::joint_state_t state;
  arm::bridge_status_t status;
  arm::drive_torque_t drive_torque;
  int64_t last_state_seq = -1;
  int64_t statuses = 0;
  int64_t command_seq = 0;
  int64_t now = 1'000'000'000;

  Harness() {
    lcm.subscribe(channels.state, [this](const uint8_t* d, size_t n, int64_t) {
      ARM_FUZZ_REQUIRE(!arm::decodeAndCheck(state, d, n));  // what the controller would accept
      last_state_seq = state.seq;
    });
    lcm.subscribe(channels.drive_torque, [this](const uint8_t* d, size_t n, int64_t) {
      ARM_FUZZ_REQUIRE(!arm::decodeAndCheck(drive_torque, d, n));  // what armctl identify would accept
    }, arm::LcmBus::Delivery::Each);
    lcm.subscribe(channels.bridge_status, [this](const uint8_t* d, size_t n, int64_t) {
      ARM_FUZZ_REQUIRE(arm::decodeChecked(status, d, n));  // what armctl would accept
      ++statuses;
    });
  }

  // MIT: every command within the motor's torque limit and ranges, and no torque nor gain unless armed.
  void checkSentMit(const CanFrame& frame, bool armed_during_step) {
    for (int i = 0; i < arm::kNumJoints; ++i) {
      const arm::can::AxisMapping& m = bridge.axis(i).mapping;
      if (frame.id != m.node_id) continue;
      const arm::MitConfig& r = config.can.mit;
      const arm::can::mit::Ranges ranges{r.position_rad[i], r.velocity_rad_s[i], r.torque_Nm[i], r.kp_max[i], r.kd_max[i]};
      const auto c = arm::can::mit::decodeCommand(frame, ranges);
      if (!c) return;  // a special frame
      const double step = 2 * ranges.torque_Nm / 4095;
      const double limit = std::abs(arm::can::motorTorque(m, m.torque_limit_Nm));
      ARM_FUZZ_REQUIRE(std::abs(c->torque_Nm) <= limit + step);
      ARM_FUZZ_REQUIRE(armed_during_step || (c->kp == 0.0 && c->kd == 0.0 && std::abs(c->torque_Nm) <= step));
    }
  }

  // Frames the bridge put on the bus since the last call: torques finite, within limits, zero unless armed.
  void checkSent(bool armed_during_step) {
    CanFrame frame;
    while (drives.receive(frame)) {
      if (kMit) {
        checkSentMit(frame, armed_during_step);
        continue;
      }
      const auto torque = odrive::decodeSetInputTorque(frame);
      if (!torque) continue;
      for (int i = 0; i < arm::kNumJoints; ++i) {
        const arm::can::AxisMapping& m = bridge.axis(i).mapping;
        if (odrive::nodeOf(frame.id) != m.node_id) continue;
        const double limit = std::abs(arm::can::motorTorque(m, m.torque_limit_Nm));
        ARM_FUZZ_REQUIRE(std::isfinite(*torque));
        ARM_FUZZ_REQUIRE(std::abs(*torque) <= limit * (1 + 1e-6));
        ARM_FUZZ_REQUIRE(*torque == 0.0f || armed_during_step);
      }
    }
  }

  void step(Script& s) {
    const bool armed_before = bridge.state() == arm::BridgeState::Armed;
    CanFrame frame;
    switch (s.byte() % 7) {
      case 0:  // any standard frame, e.g. another host's, or a query
        frame.id = s.u32() & 0x7FF;
        frame.rtr = (s.byte() & 1) != 0;
        s.fill(frame);
        drives.send(frame);
        bridge.receiveFrames(now);
        break;
      case 1: {  // a frame of one of our nodes (1, 2, 3; 0 is nobody's), any command
        const uint8_t node_cmd = s.byte();
        frame.id = odrive::frameId(node_cmd >> 6, static_cast<odrive::Cmd>(node_cmd & 0x1F));
        frame.rtr = (node_cmd & 0x20) != 0;
        s.fill(frame);
        if (kMit) {  // MIT: a reply on the master id from that node, or a frame on the motor's own id
          frame.id = (node_cmd & 0x10) != 0 ? static_cast<uint32_t>(node_cmd >> 6) : 0u;
          if (frame.id == 0) frame.data[0] = static_cast<uint8_t>(node_cmd >> 6);
        }
        drives.send(frame);
        bridge.receiveFrames(now);
        break;
      }
      case 2:  // an error frame from the bridge's own controller
        frame.error = true;
        frame.id = s.u32() & CAN_ERR_MASK;
        s.fill(frame);
        bridge_can.inject(frame);
        bridge.receiveFrames(now);
        break;
      case 3:  // time passes
        now += (1 + s.byte()) * kMs;
        bridge.onTick(now);
        break;
      case 4:  // the operator
        if (s.byte() & 1) {
          bridge.arm(now);
        } else {
          bridge.disarm(now, "fuzz");
        }
        break;
      case 5: {  // an ARM_COMMAND with any torques, answering the newest state or any
        arm::joint_command_t command;
        command.seq = ++command_seq;
        command.state_seq = (s.byte() & 1) ? last_state_seq : static_cast<int64_t>(s.u32());
        arm::sizeForTheArm(command);
        command.torque = {s.f64(), s.f64(), s.f64()};
        commands.publish(command);
        break;
      }
      case 6: {  // the transmit queue fills (ENOBUFS) or the interface goes down (ENETDOWN), or they recover
        const uint8_t b = s.byte();
        if (b & 2) {
          bridge_can.setLinkDown((b & 1) != 0);
        } else {
          network.setDown((b & 1) != 0);
        }
        break;
      }
    }
    bridge.handleLcm(now);
    checkSent(armed_before || bridge.state() == arm::BridgeState::Armed);
  }
};

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  spdlog::set_level(spdlog::level::off);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Harness h;
  h.bridge.start(h.now);
  Script script(data, size);
  for (int steps = 0; steps < 4096 && !script.done(); ++steps) h.step(script);
  h.bridge.publishStatus(h.now);
  h.bridge.handleLcm(h.now);
  ARM_FUZZ_REQUIRE(h.statuses > 0);
  return 0;
}
