#include "identify_run.hpp"

#include <arm/excitation_t.hpp>
#include <arm/joint_target_t.hpp>
#include <arm/motion_command_t.hpp>
#include <fmt/format.h>

#include <cstdlib>
#include <functional>
#include <iostream>
#include <vector>

#include "arm_loop/clock.hpp"
#include "excitation_message.hpp"
#include "follow_target.hpp"
#include "operator_commands.hpp"

namespace arm::armctl {
namespace {

constexpr int64_t kResendInterval_ns = 500'000'000;  // a target is repeated until acknowledged
constexpr double kStopWait_s = 10.0;
constexpr double kProgressInterval_s = 2.0;  // of the states' own time

int64_t wallUtimeNow() { return systemClock().wallUtime(); }

// Follows one target of the controller's until it holds after it. `send` publishes it; it is repeated until the
// status names it.
int followUntilHeld(ArmSession& session, int64_t id, const std::function<void()>& send, double silence_timeout_s,
                    const char* what, std::string& write_error) {
  ArmListener& listener = session.listener;
  int64_t last_send = 0;
  bool acknowledged = false;
  int64_t states_seen = -1;
  int64_t last_state_ns = monotonicNs();
  int64_t first_state_utime = 0;
  double next_progress_s = kProgressInterval_s;
  int64_t state_count = 0;
  while (true) {
    const bool interrupted = session.signals().consume() != 0;
    if (interrupted || !write_error.empty()) {
      std::cout << (interrupted ? "interrupted" : "the log cannot be written (" + write_error + ")")
                << ": stopping the arm\n" << std::flush;
      if (sendMotion(session, arm::motion_command_t::STOP, 0.0, kStopWait_s) == 0) waitUntilStopped(session, kStopWait_s);
      return kExitRejected;
    }
    const int64_t now = monotonicNs();
    if (!acknowledged && now - last_send >= kResendInterval_ns) {
      send();
      last_send = now;
    }
    listener.spinOnce(50);
    if (listener.hasState() && listener.state().seq != states_seen) {
      states_seen = listener.state().seq;
      last_state_ns = now;
      ++state_count;
      if (first_state_utime == 0) first_state_utime = listener.state().utime;
    }
    if (static_cast<double>(now - last_state_ns) * 1e-9 > silence_timeout_s) {
      std::cout << fmt::format("timed out: no {} for {} s; is the arm running on this LCM URL?\n",
                               session.channels.state, silence_timeout_s);
      return kExitTimeout;
    }
    if (!listener.hasStatus()) continue;
    const auto& s = listener.status();
    if (s.last_rejected_utime == id) {
      std::cout << what << " rejected: " << s.last_rejection << "\n";
      return kExitRejected;
    }
    if (!s.reflex.empty()) {
      std::cout << describeReflex(s) << "\n" << s.message << "\n";
      // The arm is not yet known: the model's error reads as a torque from outside.
      if (s.reflex == "collision") {
        std::cout << "an arm unlike its config's model trips the collision reflex on the model's error alone: for "
                     "its identification, raise controller.reflexes.collision_threshold_Nm (and contact_threshold_Nm) "
                     "above that error (docs/model.md, \"Identifying a real arm\"), then armctl recover\n";
      }
      return kExitReflex;
    }
    if (s.target_utime != id) {
      if (acknowledged) {
        std::cout << what << " ended before its end: " << (s.message.empty() ? s.mode : s.message) << "\n";
        return kExitRejected;
      }
      continue;
    }
    acknowledged = true;
    if (s.mode == "holding") return 0;
    if (s.mode == "fault") {
      std::cout << what << ": fault: " << s.message << "\n";
      return kExitRejected;
    }
    const double state_time_s = static_cast<double>(listener.state().utime - first_state_utime) * 1e-6;
    if (state_time_s >= next_progress_s) {
      std::cout << fmt::format("{}: {:.0f}% ({:.1f} s of the arm's time, motion {})\n", what,
                               s.trajectory_progress * 100.0, state_time_s, s.motion_state)
                << std::flush;
      next_progress_s = state_time_s + kProgressInterval_s;
    }
  }
}

}  // namespace

std::string recorderUrl(const std::string& url) {
  const char* env = std::getenv("LCM_DEFAULT_URL");
  std::string u = !url.empty() ? url : (env != nullptr && *env != '\0' ? env : "udpm://239.255.76.67:7667?ttl=0");
  if (u.rfind("udpm://", 0) != 0 || u.find("recv_buf_size=") != std::string::npos) return u;
  return u + (u.find('?') == std::string::npos ? "?" : "&") + "recv_buf_size=" + std::to_string(kRecorderReceiveBufferBytes);
}

void logArmTraffic(ArmSession& session, LcmLogWriter& log, std::string& write_error) {
  // The drives' torque reports and the bridge's status too: through ODrive the measured torque comes apart.
  for (const std::string& channel : {session.channels.state, session.channels.controller_status,
                                     session.channels.drive_torque, session.channels.bridge_status}) {
    session.bus.subscribe(
        channel,
        [&log, &write_error, channel](const uint8_t* data, size_t size, int64_t recv_utime) {
          if (!write_error.empty()) return;
          try {
            log.write(recv_utime, channel, data, size);
          } catch (const std::exception& e) {
            write_error = e.what();
          }
        },
        LcmBus::Delivery::Each);
  }
}

int playExcitation(ArmSession& session, LcmLogWriter& log, const FourierTrajectory& trajectory,
                   const std::string& name, double silence_timeout_s, std::string& write_error) {
  // To its start, by the controller's own joint move.
  arm::joint_target_t start;
  start.utime = wallUtimeNow();
  start.num_joints = 3;
  start.position = {trajectory.q_start[0], trajectory.q_start[1], trajectory.q_start[2]};
  Publisher<arm::joint_target_t> targets(session.bus, session.channels.joint_target);
  std::cout << fmt::format("{}: moving to the start ({:.3f}, {:.3f}, {:.3f}) rad\n", name, start.position[0],
                           start.position[1], start.position[2])
            << std::flush;
  if (const int code = followUntilHeld(session, start.utime, [&] { targets.publish(start); }, silence_timeout_s,
                                       "the move to the start", write_error);
      code != 0) {
    return code;
  }
  // The excitation, logged as sent: the log says what was played.
  const arm::excitation_t message = toExcitationMessage(trajectory, name, wallUtimeNow());
  std::vector<uint8_t> bytes(static_cast<size_t>(message.getEncodedSize()));
  message.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  Publisher<arm::excitation_t> excitations(session.bus, session.channels.excitation);
  std::cout << fmt::format("{}: playing {:.1f} s of excitation\n", name, trajectory.duration_s()) << std::flush;
  return followUntilHeld(
      session, message.utime,
      [&] {
        excitations.publish(message);
        try {
          log.write(wallUtimeNow(), session.channels.excitation, bytes.data(), bytes.size());
        } catch (const std::exception& e) {
          write_error = e.what();  // the loop stops the arm
        }
      },
      silence_timeout_s, name.c_str(), write_error);
}

}  // namespace arm::armctl
