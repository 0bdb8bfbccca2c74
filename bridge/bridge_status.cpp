// What the bridge publishes: ARM_STATE, once per round of feedback, and ARM_BRIDGE_STATUS, what the bridge, its
// axes, its bus and its command gate are doing. Both go out from the loop, so they are written into arrays and
// strings sized once: an axis error changes their contents only.
#include <algorithm>

#include "arm_loop/latency_report.hpp"
#include "arm_signing/message_auth.hpp"
#include "bridge_node.hpp"

namespace arm {
namespace {

constexpr size_t kTextCapacity = 256;

}  // namespace

void BridgeNode::publishStateIfComplete(int64_t now_ns, int64_t received_ns) {
  // One state per round of encoder estimates, sent as soon as the last axis has reported, so that the
  // controller's answer reaches the drives before their next control tick (a fixed timer out of phase
  // with the drives would add up to a period of delay, which the lecture's gains do not tolerate).
  if (!axes_.takeMotionRound()) return;
  auto& m = state_msg_;
  // Stamped when its last frame was received, not at this wake-up: a late wake-up holding several rounds
  // publishes each at its own time, and the controller's dt and identification's dq/dt stay true. Monotonic
  // underneath: a wall-clock step does not reach the controller's dt.
  m.utime = clock_.utimeAt(received_ns);
  m.seq = seq_++;
  watchLoop(m.seq - 1, now_ns);  // the drives ran from the state before this one on the commands in force
  m.command_seq = applied_command_seq_;
  m.reflex_hold = own_hold_.holding();
  const JointVector q = axes_.positions_rad();
  const JointVector w = axes_.velocities_rad_s();
  for (int i = 0; i < kNumJoints; ++i) {
    const auto j = static_cast<size_t>(i);
    m.position[j] = q[i];
    m.velocity[j] = w[i];
    m.torque[j] = axes_.jointTorque(i);
  }
  round_trip_.statePublished(m.seq, now_ns);
  if (state_publisher_.publish(m)) ++states_published_;
  gate_.statePublished(m.seq);
}

void BridgeNode::reserveStatus() {
  auto& s = status_msg_;
  s.num_axes = kNumJoints;
  s.node_id.assign(kNumJoints, 0);
  s.axis_state.assign(kNumJoints, std::string());
  s.axis_error.assign(kNumJoints, 0);
  s.axis_error_text.assign(kNumJoints, std::string());
  s.feedback_age_us.assign(kNumJoints, 0);
  for (int i = 0; i < kNumJoints; ++i) {
    s.axis_state[static_cast<size_t>(i)].reserve(kTextCapacity);
    s.axis_error_text[static_cast<size_t>(i)].reserve(kTextCapacity);
  }
  s.message.reserve(kTextCapacity);
  s.last_error_frame.reserve(kTextCapacity);
}

const char* BridgeNode::sessionName() const {
  switch (gate_.state()) {
    case LinkState::Active: return "active";
    case LinkState::Conflict: return "conflict";
    case LinkState::Guarded: return "guarded";
    case LinkState::Waiting:
    case LinkState::Timeout: break;
  }
  return "none";
}

void BridgeNode::publishStatus(int64_t now_ns) {
  auto& s = status_msg_;
  s.utime = clock_.utimeAt(now_ns);
  s.state = toString(arming_.state());
  s.message = message_;
  s.operator_command_utime = operator_command_utime_;
  s.protocol = protocol_->name();
  s.can_interface = config_.can.interface;
  for (int i = 0; i < kNumJoints; ++i) {
    const auto j = static_cast<size_t>(i);
    const AxisStatus& axis = axes_.axis(i);
    s.node_id[j] = axis.mapping.node_id;
    s.axis_state[j] = axis.state_name;
    s.axis_error[j] = static_cast<int64_t>(axis.errors);
    s.axis_error_text[j] = axis.error_text;
    const int64_t newest = std::max(axis.heartbeat.armedAtNs(), axis.encoder.armedAtNs());
    s.feedback_age_us[j] = newest < 0 ? -1 : (now_ns - newest) / 1000;
  }
  const CanCounters& can = link_.counters();
  s.frames_sent = can.frames_sent;
  s.frames_received = can.frames_received;
  s.send_failures = can.send_failures;
  s.error_frames = can.error_frames;
  s.last_error_frame = link_.lastErrorFrame();
  s.malformed_frames = can.malformed_frames;
  s.commands_unexpressible = can.commands_unexpressible;
  s.commands_fitted = can.commands_fitted;
  s.bus_load = link_.load(now_ns);
  s.bitrate_bps = config_.can.bitrate_bps;
  s.states_published = states_published_;
  s.torque_reports = drive_torque_.published();
  gate_.report(s);
  s.command_session = sessionName();
  drops_.report(s);
  reportRoundTrip(s, round_trip_);
  reportWakeupJitter(s, tick_jitter_);
  fillAuthStatus(s, messageAuthOf(bus_));
  const LoopWatch& watch = own_hold_.watch();
  s.reflex = watch.holding() ? "loop_delay" : "";  // within the short string's own buffer
  s.reflex_value = watch.holding() ? watch.lateAtTrip() : 0.0;
  s.reflex_threshold = watch.config().late_or_lost_limit;
  s.loop_delay_trips = watch.trips();
  status_publisher_.publish(s);
}

}  // namespace arm
