// Following a target or a program through the controller's status, as armctl move, move-joints and run do.
#include "follow_target.hpp"

#include <arm/motion_command_t.hpp>
#include <fmt/format.h>

#include <iostream>

#include "arm_loop/clock.hpp"
#include "arm_math/angles.hpp"
#include "arm_session.hpp"
#include "operator_commands.hpp"

namespace arm::armctl {
namespace {

constexpr int64_t kResendInterval_ns = 500'000'000;  // a target is repeated until acknowledged
constexpr int64_t kProgressInterval_ns = 500'000'000;
constexpr double kStopWait_s = 10.0;  // after Ctrl-C: for the stop to be taken, then for the arm to come to rest

std::string describeStatus(const arm::controller_status_t& s) {
  return fmt::format("tool x {:.4f} m, y {:.4f} m, alpha {:.2f} deg; error {:.2f} mm, {:.3f} deg; progress {:.0f}%",
                     s.tool_pose[0], s.tool_pose[1], radToDeg(s.tool_pose[2]), s.position_error_m * 1e3,
                     radToDeg(s.pose_error[2]), s.trajectory_progress * 100.0);
}

}  // namespace

std::string describeReflex(const arm::controller_status_t& s) {
  const std::string& unit = s.reflex_unit;
  const std::string where = s.reflex_joint > 0 ? fmt::format(" on joint {}", s.reflex_joint) : std::string();
  // The plant or bridge holds the arm on its own reflex: its status has the count, the message says so.
  if (unit.empty()) {
    return fmt::format("reflex {}{}: the plant or bridge holds the arm on its own (see its status), reaction {}",
                       s.reflex, where, s.reflex_reaction);
  }
  return fmt::format("reflex {}{}: {:.4g} {} beyond {:.4g} {}, reaction {}", s.reflex, where, s.reflex_value, unit,
                     s.reflex_threshold, unit, s.reflex_reaction);
}

// Follows one target, identified by its utime, until the controller settles its fate.
int follow(const Options& options, int64_t id, const std::function<void(LcmBus&, const Channels&)>& send,
           const std::function<void(const arm::controller_status_t&)>& on_status) {
  ArmSession session(options, ArmSession::CtrlC::Catch);
  ArmListener& listener = session.listener;
  const int64_t start = monotonicNs();
  const auto deadline = start + static_cast<int64_t>(options.timeout_s * 1e9);
  int64_t last_send = 0;
  int64_t last_progress = start;
  bool acknowledged = false;
  while (monotonicNs() < deadline) {
    if (session.signals().consume() != 0) {
      if (options.detach) {
        std::cout << "interrupted: detached, the controller goes on with the target\n";
        return kExitRejected;
      }
      std::cout << "interrupted: stopping the arm\n" << std::flush;
      if (sendMotion(session, arm::motion_command_t::STOP, 0.0, kStopWait_s) == 0) {
        waitUntilStopped(session, kStopWait_s);
      }
      return kExitRejected;
    }
    const int64_t now = monotonicNs();
    if (!acknowledged && now - last_send >= kResendInterval_ns) {
      send(session.bus, session.channels);
      last_send = now;
    }
    listener.spinOnce(50);
    if (!listener.hasStatus()) continue;
    const auto& s = listener.status();
    if (s.last_rejected_utime == id) {
      std::cout << "rejected: " << s.last_rejection << "\n";
      return kExitRejected;
    }
    if (acknowledged && !s.reflex.empty()) {
      std::cout << describeReflex(s) << "\n" << s.message << "\n";
      return kExitReflex;
    }
    if (acknowledged && s.target_type == arm::controller_status_t::TARGET_NONE && s.mode != "fault") {
      // A stop (armctl stop, the view) or a target the controller could not go on with after a fault.
      std::cout << "ended before it was reached: " << s.message << "\n";
      return kExitRejected;
    }
    if (s.target_utime == id) {
      if (!acknowledged) std::cout << "accepted: " << s.message << "\n";
      acknowledged = true;
      if (on_status) on_status(s);
      if (s.mode == "holding") {
        std::cout << (s.target_type == arm::controller_status_t::TARGET_PROGRAM ? "completed: " : "reached: ")
                  << describeStatus(s) << "\n";
        return 0;
      }
      if (s.mode == "fault") {
        std::cout << "fault: " << s.message << "\n";
        return kExitRejected;
      }
      if (monotonicNs() - last_progress >= kProgressInterval_ns) {
        std::cout << "moving: " << describeStatus(s) << "\n" << std::flush;
        last_progress = monotonicNs();
      }
    } else if (acknowledged) {
      std::cout << "superseded: the controller took another target (" << s.target_utime << ")\n";
      return kExitRejected;
    }
  }
  if (!listener.hasStatus()) {
    std::cout << fmt::format("timed out after {} s: no {} heard; is arm-controller running on this LCM URL?\n",
                             options.timeout_s, session.channels.controller_status);
  } else {
    std::cout << fmt::format("timed out after {} s: {}\n", options.timeout_s,
                             acknowledged ? "still " + listener.status().mode + ": " + describeStatus(listener.status())
                                          : std::string("the controller never acknowledged the target"));
  }
  return kExitTimeout;
}

}  // namespace arm::armctl
