#include "controller_status.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <vector>

#include "arm_lcm/status_checks.hpp"
#include "arm_loop/latency_report.hpp"
#include "arm_math/angles.hpp"
#include "arm_signing/message_auth.hpp"

namespace arm {
namespace {

void assign(std::vector<double>& out, const JointVector& v) { out.assign(v.data(), v.data() + kNumJoints); }

int8_t targetTypeOf(TargetKind kind) {
  switch (kind) {
    case TargetKind::None: return arm::controller_status_t::TARGET_NONE;
    case TargetKind::Pose: return arm::controller_status_t::TARGET_POSE;
    case TargetKind::Joint: return arm::controller_status_t::TARGET_JOINT;
    case TargetKind::Program: return arm::controller_status_t::TARGET_PROGRAM;
    case TargetKind::Excitation: return arm::controller_status_t::TARGET_EXCITATION;
  }
  return arm::controller_status_t::TARGET_NONE;
}

StatusMode shown(ControllerMode mode) {
  switch (mode) {
    case ControllerMode::Idle: return StatusMode::Idle;
    case ControllerMode::Moving: return StatusMode::Moving;
    case ControllerMode::Holding: return StatusMode::Holding;
    case ControllerMode::Fault: return StatusMode::Fault;
  }
  return StatusMode::Idle;
}

}  // namespace

const char* toString(StatusMode mode) {
  switch (mode) {
    case StatusMode::Idle: return "idle";
    case StatusMode::Moving: return "moving";
    case StatusMode::Holding: return "holding";
    case StatusMode::Rejected: return "rejected";
    case StatusMode::Fault: return "fault";
  }
  return "unknown";
}

ControllerStatus::ControllerStatus(const SystemConfig& config, const Channels& channels, LcmBus& bus,
                                   const LoopClock& clock, const Sources& sources)
    : rejected_display_ns_(static_cast<int64_t>(config.controller.rejected_display_s * 1e9)),
      state_timeout_ms_(static_cast<int>(config.controller.state_timeout_ms)),
      channels_(channels),
      bus_(bus),
      clock_(clock),
      sources_(sources),
      publisher_(bus, channels.controller_status, kMaxStatusBytes),
      waiting_text_("waiting for " + channels.state) {
  // The longest names and any note's words, so that the first reflex (or any note) does not allocate.
  msg_.reflex.reserve(32);
  msg_.reflex_reaction.reserve(16);
  msg_.message.reserve(note_text_.size());
}

void ControllerStatus::noteWords(const std::string& words) {
  note_ = Note::Words;
  note_words_ = words;
}

void ControllerStatus::noteStateStale(int64_t silent_ms) {
  note_ = Note::StateStale;
  note_ms_ = silent_ms;
}

void ControllerStatus::noteStateFreshAgain(int64_t stale_ms) {
  note_ = Note::StateFreshAgain;
  note_ms_ = stale_ms;
}

void ControllerStatus::noteDecision(const TargetDecisionRecord& decision, int64_t now_ns) {
  if (decision.accepted) {
    noteWords(decision.text);
    showing_rejection_ = false;  // a new target's acceptance is what the status says now
    return;
  }
  rejection_ = decision;
  rejection_stale_text_ = true;
  rejection_ns_ = now_ns;
  showing_rejection_ = true;
}

void ControllerStatus::noteMotionProgress() {
  const MotionController& c = sources_.controller;
  if (c.targetsDropped() != drops_seen_) {
    drops_seen_ = c.targetsDropped();
    note_ = Note::TargetDropped;
    spdlog::warn("{}", words());
  }
  const MotionState now = c.motionState();
  if (now == last_motion_state_) return;
  if (last_motion_state_ == MotionState::Stopping && c.targetKind() == TargetKind::None) {
    note_ = Note::Stopped;
    note_pose_ = c.toolPose();
  } else if (now == MotionState::Paused) {
    note_ = Note::Paused;
    note_progress_ = c.trajectoryProgress();
  }
  last_motion_state_ = now;
}

std::string_view ControllerStatus::words() {
  const size_t capacity = note_text_.size();
  char* out = note_text_.data();
  fmt::format_to_n_result<char*> r{out, 0};
  switch (note_) {
    case Note::None: r.size = 0; break;
    case Note::Words: return note_words_;
    case Note::StateStale:
      r = fmt::format_to_n(out, capacity,
                           "stale state: no {} for {} ms (controller.state_timeout_ms = {}); no commands until states "
                           "come again",
                           channels_.state, note_ms_, state_timeout_ms_);
      break;
    case Note::StateFreshAgain:
      r = fmt::format_to_n(out, capacity,
                           "{} fresh again after {} ms: resuming from the measured state (a move starts again from here)",
                           channels_.state, note_ms_);
      break;
    case Note::TargetDropped:
      r = fmt::format_to_n(out, capacity, "the target is dropped: it cannot go on from where the arm is: {}",
                           sources_.controller.dropReason());
      break;
    case Note::Stopped:
      r = fmt::format_to_n(out, capacity, "stopped: holding at x {:.4f} m, y {:.4f} m, alpha {:.4f} rad", note_pose_.x,
                           note_pose_.y, note_pose_.alpha);
      break;
    case Note::Reflex: r.size = describeReflex(sources_.reflexes, out, capacity); break;
    case Note::Paused:
      r = fmt::format_to_n(out, capacity, "paused at {:.0f}% of the move; resume plays on along the same path",
                           note_progress_ * 100.0);
      break;
  }
  note_length_ = std::min(r.size, capacity);
  return {out, note_length_};
}

StatusMode ControllerStatus::displayedMode(int64_t now_ns) const {
  const ControllerMode mode = sources_.controller.mode();
  if (mode == ControllerMode::Fault || sources_.reflexes.latched()) return StatusMode::Fault;
  if (showing_rejection_ && now_ns - rejection_ns_ < rejected_display_ns_) return StatusMode::Rejected;
  return shown(mode);
}

bool ControllerStatus::changed(int64_t now_ns) const {
  return !published_ || displayedMode(now_ns) != last_published_mode_ ||
         sources_.controller.motionState() != last_published_motion_state_;
}

void ControllerStatus::publish(int64_t now_ns) {
  const MotionController& c = sources_.controller;
  const ControllerCounters& counters = sources_.counters;
  const StatusMode mode = displayedMode(now_ns);
  if (rejection_stale_text_) {
    rejection_text_ = describe(rejection_, channels_.state);
    rejection_stale_text_ = false;
  }
  auto& s = msg_;
  s.utime = clock_.utimeAt(now_ns);
  s.mode = toString(mode);
  if (counters.states_received == 0) {
    s.message = waiting_text_;  // before the very first state only: in a stale fault the message says why
  } else if (mode == StatusMode::Rejected) {
    s.message = rejection_text_;
  } else {
    s.message = words();
  }
  s.target_type = targetTypeOf(c.targetKind());
  const bool has_target = c.targetKind() != TargetKind::None;
  s.target_utime = has_target ? c.targetId() : 0;
  const Pose2d target = c.targetPose();
  s.target_pose[0] = target.x;
  s.target_pose[1] = target.y;
  s.target_pose[2] = target.alpha;
  s.target_elbow = c.targetElbow() == Elbow::Up ? arm::pose_target_t::ELBOW_UP : arm::pose_target_t::ELBOW_DOWN;
  s.last_rejected_utime = sources_.intake.lastRejectedId();
  s.last_rejection = rejection_text_;
  s.num_joints = kNumJoints;
  assign(s.target_q, c.targetJoints());
  assign(s.q_ref, c.qRef());
  assign(s.q, c.q());
  assign(s.q_error, c.qRef() - c.q());
  const ReflexGuard& reflexes = sources_.reflexes;
  assign(s.torque, reflexes.overridesLaw() ? reflexes.command().torque_Nm : c.torque());
  const Pose2d tool = c.toolPose();
  s.tool_pose[0] = tool.x;
  s.tool_pose[1] = tool.y;
  s.tool_pose[2] = tool.alpha;
  s.pose_error[0] = has_target ? target.x - tool.x : 0.0;
  s.pose_error[1] = has_target ? target.y - tool.y : 0.0;
  s.pose_error[2] = has_target ? wrapToPi(target.alpha - tool.alpha) : 0.0;
  s.position_error_m = std::hypot(s.pose_error[0], s.pose_error[1]);
  s.trajectory_progress = c.trajectoryProgress();
  // An excitation is no line or curve: no path is shown for it.
  const bool has_path = has_target && c.targetKind() != TargetKind::Excitation;
  s.path_space = !has_path                               ? arm::controller_status_t::PATH_NONE
                 : c.pathSpace() == PathSpace::Pose ? arm::controller_status_t::PATH_POSE
                                                     : arm::controller_status_t::PATH_JOINT;
  const PathPiece& piece = c.currentPiece();
  const Eigen::Vector3d mid = piece.point(0.5 * piece.length());
  for (int i = 0; i < 3; ++i) {
    s.path_start[i] = has_path ? piece.start()[i] : 0.0;
    s.path_goal[i] = has_path ? piece.end()[i] : 0.0;
    s.path_mid[i] = has_path ? mid[i] : 0.0;
  }
  s.path_curved = has_path && piece.kind() != PathPiece::Kind::Line ? 1 : 0;
  s.motion_state = toString(c.motionState());
  s.speed_override = c.speedOverride();
  s.speed_rate = c.speedRate();
  const MotionCommands& motion = sources_.motion;
  s.motion_utime = motion.utime();
  s.motion_action = motion.action();
  s.motion_refused = motion.refused() ? 1 : 0;
  s.motion_reply = motion.reply();
  const bool program = c.targetKind() == TargetKind::Program;
  if (program || c.targetKind() == TargetKind::Excitation) {
    s.program_name = sources_.intake.programName();  // into the message's own capacity
  } else {
    s.program_name.clear();
  }
  s.program_move = program ? c.moveIndex() + 1 : 0;
  s.program_moves = program ? c.moveCount() : 0;
  s.states_received = counters.states_received;
  s.commands_sent = counters.commands_sent;
  s.targets_accepted = sources_.intake.accepted();
  s.targets_rejected = sources_.intake.rejected();
  s.states_lost = counters.states_lost;
  s.state_timeouts = counters.state_timeouts;
  sources_.drops.report(s);
  const LatencyHistogram& latency = sources_.handler_latency;
  s.handler_latency_p50_us = toUs(latency.percentile_ns(0.50));
  s.handler_latency_p99_us = toUs(latency.percentile_ns(0.99));
  s.handler_latency_max_us = toUs(latency.max_ns());
  s.handler_count = latency.count();
  fillAuthStatus(s, messageAuthOf(bus_));
  const ReflexResult& reflex = reflexes.result();
  if (reflex.tripped()) {
    s.reflex = reflexName(reflex.reflex);
    s.reflex_reaction = reactionName(reflexes.reaction().reaction());
    s.reflex_unit = reflex.by_peer ? "" : reflexUnit(reflex.reflex);  // within the short string's own buffer
  } else {
    s.reflex.clear();
    s.reflex_reaction.clear();
    s.reflex_unit.clear();
  }
  s.reflex_joint = reflex.tripped() ? reflex.joint : 0;
  s.reflex_value = reflex.value;
  s.reflex_threshold = reflex.threshold;
  s.reflex_utime = reflexes.tripUtime();
  s.contact = reflex.contact ? 1 : 0;
  assign(s.external_torque, reflex.external_torque_Nm);
  publisher_.publish(s);
  if (mode != last_published_mode_ || !published_) {
    spdlog::info("mode {}{}{}", s.mode, s.message.empty() ? "" : ": ", s.message);
  }
  last_published_mode_ = mode;
  last_published_motion_state_ = c.motionState();
  published_ = true;
}

}  // namespace arm
