// armctl stop / pause / resume / speed / recover: one ARM_MOTION command, repeated until the controller's status
// names it. Exit 0 when the controller took it, 1 when it refused it, 3 when no controller answered.
#include <arm/motion_command_t.hpp>
#include <fmt/format.h>

#include <iostream>

#include "arm_lcm/message_checks.hpp"
#include "arm_loop/clock.hpp"
#include "armctl.hpp"
#include "operator_commands.hpp"

namespace arm::armctl {
namespace {

constexpr int64_t kMotionResendInterval_ns = 100'000'000;

}  // namespace

int sendMotion(ArmSession& session, int8_t action, double speed, double timeout_s) {
  ArmListener& listener = session.listener;
  arm::motion_command_t command;
  command.utime = wallUtime();
  command.action = action;
  command.speed = speed;
  Publisher<arm::motion_command_t> publisher(session.bus, session.channels.motion);
  const int64_t deadline = monotonicNs() + static_cast<int64_t>(timeout_s * 1e9);
  int64_t last_send = 0;
  while (monotonicNs() < deadline) {
    if (monotonicNs() - last_send >= kMotionResendInterval_ns) {
      publisher.publish(command);
      last_send = monotonicNs();
    }
    listener.spinOnce(20);
    if (!listener.hasStatus() || listener.status().motion_utime != command.utime) continue;
    const auto& s = listener.status();
    std::cout << (s.motion_refused ? "refused: " : "") << s.motion_reply << "\n" << std::flush;
    return s.motion_refused ? kExitRejected : 0;
  }
  std::cout << fmt::format("timed out after {} s: no {} acknowledged the {}; is arm-controller running on this LCM "
                           "URL?\n", timeout_s, session.channels.controller_status, motionActionName(action));
  return kExitTimeout;
}

int waitUntilStopped(ArmSession& session, double timeout_s) {
  ArmListener& listener = session.listener;
  const int64_t deadline = monotonicNs() + static_cast<int64_t>(timeout_s * 1e9);
  while (monotonicNs() < deadline) {
    if (session.signals().consume() != 0) return kExitRejected;  // a second Ctrl-C: leave at once
    listener.spinOnce(20);
    const auto& s = listener.status();
    if (s.motion_state != "stopping" && s.mode != "moving") {
      std::cout << s.mode << ": " << s.message << "\n";
      return 0;
    }
  }
  std::cout << fmt::format("still {} after {} s: {}\n", listener.status().motion_state, timeout_s,
                           listener.status().message);
  return kExitTimeout;
}

int motionCommand(const Options& options, int8_t action) {
  ArmSession session(options, ArmSession::CtrlC::Catch);
  const int status = sendMotion(session, action, options.speed_percent / 100.0, options.motion_timeout_s);
  if (status != 0 || action != arm::motion_command_t::STOP || !options.wait) return status;
  return waitUntilStopped(session, options.motion_timeout_s + 10.0);
}

}  // namespace arm::armctl
