// armctl bridge jog JOINT --by ANGLE: the first move of a real arm. It refuses while the bridge is armed or a
// controller publishes ARM_COMMAND, arms the bridge, answers every ARM_STATE itself with jog_law.hpp's torques
// until the joint has arrived, then disarms the bridge: the arm is unpowered at the end.
#include <arm/bridge_command_t.hpp>
#include <arm/joint_command_t.hpp>
#include <arm/joint_state_t.hpp>
#include <fmt/format.h>

#include <iostream>

#include "arm_lcm/message_checks.hpp"
#include "arm_lcm/message_conversions.hpp"
#include "arm_loop/clock.hpp"
#include "arm_math/angles.hpp"
#include "arm_session.hpp"
#include "armctl.hpp"
#include "jog_law.hpp"

namespace arm::armctl {
namespace {

constexpr int64_t kListen_ns = 500'000'000;     // for a controller's ARM_COMMAND, and for the bridge's status
constexpr double kArrived_rad = 0.5 * 3.141592653589793 / 180.0;
constexpr double kSettleTimeout_s = 10.0;

// Sends an operator request until the bridge's status acknowledges it, then waits for the state it leads to.
bool requestAndWait(LcmBus& bus, ArmListener& listener, const Channels& channels, const std::string& action,
                    const std::string& state, int64_t timeout_ns) {
  arm::bridge_command_t command;
  command.utime = wallUtime();
  command.action = action;
  command.joint = 0;
  Publisher<arm::bridge_command_t> publisher(bus, channels.bridge_command);
  const int64_t deadline = monotonicNs() + timeout_ns;
  int64_t last_send = 0;
  while (monotonicNs() < deadline) {
    const bool acknowledged = listener.hasBridgeStatus() && listener.bridgeStatus().operator_command_utime == command.utime;
    if (acknowledged && listener.bridgeStatus().state == state) return true;
    if (!acknowledged && monotonicNs() - last_send > 300'000'000) {
      publisher.publish(command);
      last_send = monotonicNs();
    }
    listener.spinOnce(20);
  }
  return false;
}

}  // namespace

int jog(const Options& options) {
  if (options.bridge_joint == 0 || options.jog_by == 0.0) {
    std::cout << "armctl bridge jog needs the joint (1 to 3) and --by ANGLE, not zero\n";
    return 2;
  }
  ArmSession session(options, ArmSession::CtrlC::Exit);
  const SystemConfig& config = session.config;
  const Channels& channels = session.channels;
  LcmBus& bus = session.bus;
  ArmListener& listener = session.listener;
  // Any controller counts, signed or not: one without the key still drives a bridge that has none.
  LcmBus unchecked(config.lcm.url);
  int64_t foreign_commands = 0;
  unchecked.subscribe(channels.command, [&](const uint8_t*, size_t, int64_t) { ++foreign_commands; },
                      LcmBus::Delivery::Each);
  const int64_t listen_until = monotonicNs() + kListen_ns;
  while (monotonicNs() < listen_until || !listener.hasBridgeStatus()) {
    if (monotonicNs() > listen_until + 2 * kListen_ns) break;
    listener.spinOnce(20);
    unchecked.handleReady();
  }
  if (!listener.hasBridgeStatus()) {
    std::cout << "no " << channels.bridge_status << " heard: is arm-bridge running on this LCM URL?\n";
    return kExitTimeout;
  }
  const std::string bridge_state = listener.bridgeStatus().state;
  if (bridge_state == "armed" || bridge_state == "arming") {
    std::cout << "refused: the bridge is " << bridge_state << "; jog is a bring-up step (armctl bridge disarm first)\n";
    return kExitRejected;
  }
  if (foreign_commands > 0) {
    std::cout << "refused: a controller is publishing " << channels.command << "; stop it first\n";
    return kExitRejected;
  }
  if (!listener.hasState()) {
    std::cout << "no " << channels.state << " heard from the bridge: are the drives answering?\n";
    return kExitTimeout;
  }
  JogSettings settings;
  settings.joint = options.bridge_joint - 1;
  settings.delta_rad = angleArg(options, options.jog_by);
  settings.speed_rad_s = angleArg(options, options.jog_speed);
  settings.torque_limit_Nm = options.jog_torque_limit_Nm;
  const JointVector q_start = toJointVector(listener.state().position);
  const JogLaw law(config, settings, q_start);
  std::cout << fmt::format("jog joint {} by {:.2f} deg at {:.2f} deg/s, its torque within {:.3f} N m; the others "
                           "held at ({:.2f}, {:.2f}, {:.2f}) deg\n", options.bridge_joint, radToDeg(settings.delta_rad),
                           radToDeg(settings.speed_rad_s), law.limits()[settings.joint], radToDeg(q_start[0]),
                           radToDeg(q_start[1]), radToDeg(q_start[2]));

  // Every state answered from the moment the bridge arms: its gate follows a session that answers its states.
  arm::joint_command_t command;
  sizeForTheArm(command);
  Publisher<arm::joint_command_t> commands(bus, channels.command);
  int64_t seq = 0;
  int64_t start_ns = -1;
  bool arrived = false;
  bool lost = false;  // a joint cannot follow its reference under its limit
  JointVector q = q_start, w = JointVector::Zero();
  bus.subscribe(channels.state, [&](const uint8_t* data, size_t size, int64_t) {
    arm::joint_state_t s;
    if (!decodeChecked(s, data, size) || check(s)) return;
    if (start_ns < 0) start_ns = monotonicNs();
    q = toJointVector(s.position);
    w = toJointVector(s.velocity);
    const double t = static_cast<double>(monotonicNs() - start_ns) * 1e-9;
    const JointVector tau = law.torque(q, w, t);
    command.utime = wallUtime();
    command.seq = seq++;
    command.state_seq = s.seq;
    for (int i = 0; i < kNumJoints; ++i) command.torque[static_cast<size_t>(i)] = tau[i];
    commands.publish(command);
    arrived = t >= law.durationS() && law.arrived(q, w, kArrived_rad);
    lost = lost || law.lost(q, t);
  }, LcmBus::Delivery::Each);
  if (!requestAndWait(bus, listener, channels, "arm", "armed", msToNs(config.bridge.startup_timeout_ms) + 3'000'000'000)) {
    std::cout << "the bridge did not arm: " << listener.bridgeStatus().message << "\n";
    requestAndWait(bus, listener, channels, "disarm", "idle", 3'000'000'000);
    return kExitRejected;
  }
  start_ns = -1;  // the jog's clock starts with the first state answered armed
  lost = false;
  const int64_t deadline = monotonicNs() + static_cast<int64_t>((law.durationS() + kSettleTimeout_s) * 1e9);
  while (!arrived && !lost && monotonicNs() < deadline && listener.bridgeStatus().state == "armed") listener.spinOnce(20);
  const bool ok = arrived;
  const std::string why = lost ? fmt::format("a joint fell {:.0f} deg behind its reference: the torque limit is too "
                                             "small for it (--torque-limit), or the model's gravity is off",
                                             radToDeg(JogLaw::kLostRad))
                          : listener.bridgeStatus().state != "armed" ? "the bridge left armed: " + listener.bridgeStatus().message
                                                                     : "";
  requestAndWait(bus, listener, channels, "disarm", "idle", 3'000'000'000);
  std::cout << fmt::format("{}: joints ({:.2f}, {:.2f}, {:.2f}) deg; the bridge is disarmed, the arm unpowered\n",
                           ok ? "arrived" : "did not arrive", radToDeg(q[0]), radToDeg(q[1]), radToDeg(q[2]));
  if (!why.empty()) std::cout << why << "\n";
  return ok ? 0 : kExitRejected;
}

}  // namespace arm::armctl
