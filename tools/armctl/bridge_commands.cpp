// armctl bridge arm | disarm | status: the operator's side of arm-bridge's explicit recovery; and the bring-up
// steps (scan, errors, calibrate JOINT, set-zero JOINT), which the bridge refuses while armed.
#include <arm/bridge_command_t.hpp>
#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "arm_loop/clock.hpp"
#include "arm_session.hpp"
#include "armctl.hpp"

namespace arm::armctl {
namespace {

constexpr int64_t kWaitForStatus_ns = 3'000'000'000;
constexpr int64_t kResend_ns = 300'000'000;
constexpr int64_t kCalibrationTimeout_ns = 60'000'000'000;
constexpr int64_t kZeroPause_ns = 1'500'000'000;  // MIT drives stop answering for about a second after set zero

bool startsWith(const std::string& text, const char* prefix) { return text.rfind(prefix, 0) == 0; }

// Spins until `done` holds for the newest status, or the deadline; returns whether it held.
template <class Done>
bool waitForStatus(ArmListener& listener, int64_t timeout_ns, Done done) {
  const int64_t deadline = monotonicNs() + timeout_ns;
  while (monotonicNs() < deadline) {
    listener.spinOnce(20);
    if (listener.hasBridgeStatus() && done(listener.bridgeStatus())) return true;
  }
  return false;
}

// After the bridge acknowledged a bring-up step: its outcome, as the status's message says it.
int followBringUp(const Options& options, ArmListener& listener) {
  const arm::bridge_status_t& s = listener.bridgeStatus();
  if (startsWith(s.message, "refused:")) {
    std::cout << s.message << "\n";
    return kExitRejected;
  }
  const auto j = static_cast<size_t>(options.bridge_joint - 1);
  if (options.action == "scan" || options.action == "errors") {
    const char* outcome = options.action == "scan" ? "scan: nodes heard" : "errors: node";
    if (!waitForStatus(listener, kWaitForStatus_ns, [&](const auto& st) { return startsWith(st.message, outcome); })) {
      std::cout << "arm-bridge did not finish '" << options.action << "' within 3 s\n";
      return kExitTimeout;
    }
    std::cout << listener.bridgeStatus().message << "\n";
    return 0;
  }
  if (options.action == "calibrate") {
    std::cout << s.message << "\n";
    const bool started = waitForStatus(listener, kWaitForStatus_ns, [&](const auto& st) {
      return st.axis_state.size() > j && st.axis_state[j] == "FULL_CALIBRATION_SEQUENCE";
    });
    if (!started) {
      std::cout << "joint " << options.bridge_joint << " did not start calibrating: " << s.axis_state[j] << ", errors "
                << s.axis_error_text[j] << "\n";
      return kExitRejected;
    }
    const bool done = waitForStatus(listener, kCalibrationTimeout_ns, [&](const auto& st) {
      return st.axis_state[j] != "FULL_CALIBRATION_SEQUENCE";
    });
    const arm::bridge_status_t& after = listener.bridgeStatus();
    std::cout << fmt::format("joint {}: {}, errors {}\n", options.bridge_joint, after.axis_state[j],
                             after.axis_error_text[j]);
    return done && after.axis_error[j] == 0 ? 0 : kExitRejected;
  }
  // set-zero: the drive pauses, then answers again from its new zero.
  std::cout << s.message << "\n";
  waitForStatus(listener, kZeroPause_ns, [](const auto&) { return false; });
  const bool back = waitForStatus(listener, kWaitForStatus_ns, [&](const auto& st) {
    return st.feedback_age_us.size() > j && st.feedback_age_us[j] >= 0 && st.feedback_age_us[j] < 100'000;
  });
  std::cout << (back ? fmt::format("joint {} answers again from its new zero\n", options.bridge_joint)
                     : fmt::format("joint {} has not answered since\n", options.bridge_joint));
  return back ? 0 : kExitTimeout;
}

void printStatus(const arm::bridge_status_t& s, bool json) {
  if (json) {
    nlohmann::json axes = nlohmann::json::array();
    for (int i = 0; i < s.num_axes; ++i) {
      const auto j = static_cast<size_t>(i);
      axes.push_back({{"node_id", s.node_id[j]}, {"state", s.axis_state[j]}, {"error", s.axis_error[j]},
                      {"error_text", s.axis_error_text[j]}, {"feedback_age_us", s.feedback_age_us[j]}});
    }
    const nlohmann::json out = {{"state", s.state}, {"message", s.message}, {"protocol", s.protocol},
                                {"can_interface", s.can_interface}, {"bus_load", s.bus_load},
                                {"bitrate_bps", s.bitrate_bps}, {"frames_sent", s.frames_sent},
                                {"frames_received", s.frames_received}, {"send_failures", s.send_failures},
                                {"error_frames", s.error_frames}, {"last_error_frame", s.last_error_frame},
                                {"malformed_frames", s.malformed_frames}, {"states_published", s.states_published},
                                {"torque_reports", s.torque_reports},
                                {"commands_received", s.commands_received},
                                {"commands_unexpressible", s.commands_unexpressible}, {"axes", axes}};
    std::cout << out.dump(2) << "\n";
    return;
  }
  std::cout << fmt::format("bridge {} on {} ({}): {}\n", s.state, s.can_interface, s.protocol, s.message);
  std::cout << fmt::format("  bus load {:.1f}% of {:.0f} bit/s; frames sent {}, received {}, send failures {}, "
                           "error frames {}{}\n", s.bus_load * 100.0, s.bitrate_bps, s.frames_sent, s.frames_received,
                           s.send_failures, s.error_frames,
                           s.last_error_frame.empty() ? "" : " (last: " + s.last_error_frame + ")");
  for (int i = 0; i < s.num_axes; ++i) {
    const auto j = static_cast<size_t>(i);
    std::cout << fmt::format("  joint {} node {:>2}: {:<22} error {} ; feedback {:.1f} ms ago\n", i + 1,
                             s.node_id[j], s.axis_state[j], s.axis_error_text[j],
                             static_cast<double>(s.feedback_age_us[j]) / 1000.0);
  }
}

}  // namespace

int bridge(const Options& options) {
  ArmSession session(options, ArmSession::CtrlC::Exit);
  ArmListener& listener = session.listener;
  const int64_t deadline = monotonicNs() + kWaitForStatus_ns;
  if (options.action == "status") {
    while (monotonicNs() < deadline && !listener.hasBridgeStatus()) listener.spinOnce(50);
  } else {
    // The request is repeated until the bridge's status says it acted on it (UDP may drop one).
    arm::bridge_command_t command;
    command.utime = wallUtime();
    command.action = options.action;
    command.joint = options.bridge_joint;
    if ((options.action == "calibrate" || options.action == "set-zero") && options.bridge_joint == 0) {
      std::cout << "armctl bridge " << options.action << " needs the joint: 1, 2 or 3\n";
      return 2;  // a usage error, as CLI11 gives
    }
    Publisher<arm::bridge_command_t> publisher(session.bus, session.channels.bridge_command);
    int64_t last_send = 0;
    while (monotonicNs() < deadline &&
           !(listener.hasBridgeStatus() && listener.bridgeStatus().operator_command_utime == command.utime)) {
      if (monotonicNs() - last_send > kResend_ns) {
        publisher.publish(command);
        last_send = monotonicNs();
      }
      listener.spinOnce(20);
    }
    if (!listener.hasBridgeStatus() || listener.bridgeStatus().operator_command_utime != command.utime) {
      std::cout << "arm-bridge did not acknowledge '" << options.action << "' within 3 s\n";
      if (listener.hasBridgeStatus()) printStatus(listener.bridgeStatus(), options.json);
      return kExitTimeout;
    }
    std::cout << "arm-bridge acted on '" << options.action << "'\n";
    if (options.action != "arm" && options.action != "disarm") return followBringUp(options, listener);
  }
  if (listener.hasBridgeStatus()) {
    printStatus(listener.bridgeStatus(), options.json);
    return listener.bridgeStatus().state == "fault" ? kExitRejected : 0;
  }
  std::cout << "no " << session.channels.bridge_status << " heard: is arm-bridge running on this LCM URL?\n";
  return kExitTimeout;
}

}  // namespace arm::armctl
