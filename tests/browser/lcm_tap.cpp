// The browser test's ears on LCM: prints what it hears on the arm's channels as JSON lines, so that a test in
// another language sees the real messages. Targets every one; states and controller statuses at most 20 times
// a second. Usage: lcm_tap LCM_URL [CHANNEL_PREFIX]
#include <nlohmann/json.hpp>

#include <iostream>
#include <string>

#include "arm_lcm/channels.hpp"
#include "arm_lcm/lcm_bus.hpp"
#include "arm_lcm/message_checks.hpp"
#include "arm_lcm/status_checks.hpp"
#include "arm_loop/clock.hpp"

namespace {

constexpr int64_t kDecimation_ns = 50'000'000;

void print(const nlohmann::json& line) { std::cout << line.dump() << std::endl; }

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: lcm_tap LCM_URL [CHANNEL_PREFIX]\n";
    return 2;
  }
  const arm::Channels channels = arm::Channels::withPrefix(argc > 2 ? argv[2] : "");
  arm::LcmBus bus(argv[1]);
  int64_t last_state = 0;
  int64_t last_status = 0;
  const auto each = arm::LcmBus::Delivery::Each;
  bus.subscribe(channels.pose_target, [&](const uint8_t* d, size_t n, int64_t) {
    arm::pose_target_t t;
    if (!arm::decodeChecked(t, d, n)) return;
    print({{"channel", "ARM_TARGET"}, {"utime", t.utime}, {"x", t.x}, {"y", t.y}, {"alpha", t.alpha}, {"elbow", t.elbow}});
  }, each);
  bus.subscribe(channels.joint_target, [&](const uint8_t* d, size_t n, int64_t) {
    arm::joint_target_t t;
    if (!arm::decodeChecked(t, d, n)) return;
    print({{"channel", "ARM_JOINT_TARGET"}, {"utime", t.utime}, {"q", t.position}});
  }, each);
  bus.subscribe(channels.state, [&](const uint8_t* d, size_t n, int64_t) {
    arm::joint_state_t s;
    const int64_t now = arm::monotonicNs();
    if (now - last_state < kDecimation_ns || !arm::decodeChecked(s, d, n)) return;
    last_state = now;
    print({{"channel", "ARM_STATE"}, {"seq", s.seq}, {"q", s.position}});
  }, each);
  bus.subscribe(channels.controller_status, [&](const uint8_t* d, size_t n, int64_t) {
    arm::controller_status_t s;
    const int64_t now = arm::monotonicNs();
    if (now - last_status < kDecimation_ns || !arm::decodeChecked(s, d, n)) return;
    last_status = now;
    print({{"channel", "ARM_CONTROLLER_STATUS"}, {"mode", s.mode}, {"target_utime", s.target_utime},
           {"last_rejected_utime", s.last_rejected_utime}, {"last_rejection", s.last_rejection},
           {"tool_pose", {s.tool_pose[0], s.tool_pose[1], s.tool_pose[2]}}, {"q", s.q}, {"reflex", s.reflex},
           {"reflex_joint", s.reflex_joint}, {"reflex_value", s.reflex_value}, {"reflex_threshold", s.reflex_threshold},
           {"reflex_unit", s.reflex_unit}, {"reflex_reaction", s.reflex_reaction}});
  }, each);
  while (bus.handleWithin(100) >= 0) {
  }
  return 1;
}
