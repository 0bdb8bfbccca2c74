// armctl watch: one line of live state and status at a time, until Ctrl-C or --count lines.
#include <fmt/format.h>

#include <iostream>

#include "arm_loop/clock.hpp"
#include "arm_math/angles.hpp"
#include "arm_session.hpp"
#include "armctl.hpp"
#include "follow_target.hpp"

namespace arm::armctl {
namespace {

// A status's keys (so that an operator sees each process take a rotated key), and what it rejected.
template <class Status>
std::string authText(const Status& s, bool separate = true) {
  if (s.auth != "authenticated") return "";
  std::string text = (separate ? " | signed, key " : ", signed, key ") + s.auth_key_id;
  if (!s.auth_accept_key_id.empty()) text += " (also accepts " + s.auth_accept_key_id + ")";
  const int64_t rejected = s.auth_rejected_unsigned + s.auth_rejected_bad_mac + s.auth_rejected_replay +
                           s.auth_rejected_window;
  if (rejected > 0) {
    text += fmt::format(", rejected {} unsigned, {} bad MAC, {} replay, {} window", s.auth_rejected_unsigned,
                        s.auth_rejected_bad_mac, s.auth_rejected_replay, s.auth_rejected_window);
  }
  if (!s.auth_key_error.empty()) text += ", KEY FILES: " + s.auth_key_error;
  return text;
}

// A snapshot (--count 1) read before the statuses arrive would read as if their processes were not running. So the
// first line waits for the state, the controller's status and a status of the plant or the bridge (one of them
// publishes the state), for at most a second past the interval; then for the other of the two (both are there on
// emulated drives, one of them otherwise), for three of their 10 Hz periods after the first came.
constexpr int64_t kFirstLineLongestWaitNs = 1'000'000'000;
constexpr int64_t kSecondPeerWaitNs = 300'000'000;

class FirstLine {
 public:
  explicit FirstLine(int64_t due_ns) : due_ns_(due_ns) {}
  bool ready(const ArmListener& listener, int64_t now_ns) {
    const bool plant = listener.hasPlantStatus();
    const bool bridge = listener.hasBridgeStatus();
    if (first_peer_ns_ == 0 && (plant || bridge)) first_peer_ns_ = now_ns;
    if (now_ns < due_ns_) return false;
    if (now_ns >= due_ns_ + kFirstLineLongestWaitNs) return true;
    if (!listener.hasState() || !listener.hasStatus() || first_peer_ns_ == 0) return false;
    return (plant && bridge) || now_ns >= first_peer_ns_ + kSecondPeerWaitNs;
  }

 private:
  int64_t due_ns_;
  int64_t first_peer_ns_ = 0;  // when the plant's or the bridge's status was first heard
};

}  // namespace

int watch(const Options& options) {
  ArmSession session(options, ArmSession::CtrlC::Catch);  // with a key, only genuine states are shown
  ArmListener& listener = session.listener;
  const auto interval = static_cast<int64_t>(options.interval_s * 1e9);
  FirstLine first_line(monotonicNs() + interval);
  int64_t next = 0;
  int printed = 0;
  while (options.count == 0 || printed < options.count) {
    if (session.signals().consume() != 0) break;
    listener.spinOnce(20);
    const int64_t now = monotonicNs();
    if (printed == 0) {
      if (!first_line.ready(listener, now)) continue;
      next = now + interval;
    } else {
      if (now < next) continue;
      next += interval;
      if (next <= now) next += ((now - next) / interval + 1) * interval;  // lines missed are skipped, not bunched
    }
    std::string line;
    if (listener.hasState()) {
      const auto& st = listener.state();
      line += fmt::format("state seq {:>8}  q ({:8.3f}, {:8.3f}, {:8.3f}) deg  torque ({:7.3f}, {:7.3f}, {:7.3f}) N m",
                          st.seq, radToDeg(st.position[0]), radToDeg(st.position[1]), radToDeg(st.position[2]),
                          st.torque[0], st.torque[1], st.torque[2]);
    } else {
      line += "state: none yet";
    }
    if (listener.hasStatus()) {
      const auto& s = listener.status();
      line += fmt::format(" | {:<8} tool ({:.4f}, {:.4f}, {:.2f} deg) err {:.2f} mm", s.mode, s.tool_pose[0],
                          s.tool_pose[1], radToDeg(s.tool_pose[2]), s.position_error_m * 1e3);
      if (s.program_moves > 0) line += fmt::format(" | move {}/{}", s.program_move, s.program_moves);
      if (s.motion_state != "running") line += " | " + s.motion_state;
      if (s.speed_override < 1.0) line += fmt::format(" | speed {:.0f}%", s.speed_override * 100.0);
      if (!s.reflex.empty()) line += " | " + describeReflex(s) + " (armctl recover)";
      if (s.contact != 0 && s.external_torque.size() == 3) {
        line += fmt::format(" | contact: external torque ({:.2f}, {:.2f}, {:.2f}) N m", s.external_torque[0],
                            s.external_torque[1], s.external_torque[2]);
      }
      if (!s.message.empty()) line += " | " + s.message;
      line += authText(s);
    } else {
      line += " | controller: none yet";
    }
    if (listener.hasPlantStatus()) {
      line += " | plant " + listener.plantStatus().command_link + authText(listener.plantStatus(), false);
    }
    if (listener.hasBridgeStatus()) {
      const auto& b = listener.bridgeStatus();
      line += fmt::format(" | bridge {} load {:.0f}%", b.state, b.bus_load * 100.0) + authText(b, false);
    }
    std::cout << line << "\n" << std::flush;
    ++printed;
  }
  return 0;
}

}  // namespace arm::armctl
