#include "controller_node.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "arm_math/angles.hpp"
#include "arm_runtime/clock.hpp"
#include "arm_runtime/event_loop.hpp"
#include "arm_runtime/latency_report.hpp"
#include "arm_runtime/status_checks.hpp"
#include "arm_runtime/message_auth.hpp"
#include "program_message.hpp"

namespace arm {
namespace {

constexpr const char* kSupersededByStop = "a stop came after it: the target is not taken";

void assign(std::vector<double>& out, const JointVector& v) { out.assign(v.data(), v.data() + kNumJoints); }

}  // namespace

ControllerNode::ControllerNode(const SystemConfig& config, LcmBus& bus, const ClockSource& clock)
    : config_(config),
      channels_(Channels::withPrefix(config.lcm.channel_prefix)),
      bus_(bus),
      clock_(clock),
      controller_(motionControllerConfig(config)),
      command_publisher_(bus, channels_.command),
      status_publisher_(bus, channels_.controller_status) {
  sizeForTheArm(command_msg_);
  state_msg_.position.reserve(kNumJoints);
  // Every state is checked, so that a flood of bad ones cannot hide a good one; the newest good one is
  // answered once the waiting messages are taken in.
  bus_.subscribe(channels_.state, [this](const uint8_t* d, size_t n, int64_t) { onState(d, n); },
                 LcmBus::Delivery::Each);
  bus_.onDrained([this] {
    answerNewestState();
    if (motion_ack_due_) publishStatus(lcm_now_ns_);  // the motion commands of this wake-up, answered at once
  });
  // The newest target or program of a wake-up is taken (a program is planned whole: one per wake-up at most),
  // after every motion command of that wake-up; what arrived before a stop is refused (supersededByStop).
  bus_.subscribe(channels_.pose_target, [this](const uint8_t* d, size_t n, int64_t t) {
    target_recv_utime_ = t;
    onPoseTarget(d, n);
  });
  bus_.subscribe(channels_.joint_target, [this](const uint8_t* d, size_t n, int64_t t) {
    target_recv_utime_ = t;
    onJointTarget(d, n);
  });
  bus_.subscribe(channels_.program, [this](const uint8_t* d, size_t n, int64_t t) {
    target_recv_utime_ = t;
    onProgram(d, n);
  });
  // Every motion command is taken in: garbage on the channel must not hide a stop behind it.
  bus_.subscribe(channels_.motion, [this](const uint8_t* d, size_t n, int64_t t) { onMotion(d, n, t); },
                 LcmBus::Delivery::Each);
}

int ControllerNode::handleLcm(int64_t now_ns, int max_messages) {
  lcm_now_ns_ = now_ns;
  // Arrival order matters only among the messages of one wake-up (motion commands are read in order, targets
  // are taken in after them): what came before is settled, so a wall clock stepped since cannot confuse it.
  wake_stop_recv_utime_ = 0;
  wake_pause_ = {};
  return bus_.handleReady(max_messages);
}

void ControllerNode::onState(const uint8_t* data, size_t size) {
  const int64_t now = lcm_now_ns_;
  if (const auto reason = decodeAndCheck(incoming_state_, data, size)) return drops_.drop(channels_.state, *reason, now);
  const int64_t previous_seq = state_order_.lastSeq();
  const StreamOrder::Verdict order = state_order_.next(incoming_state_.seq, incoming_state_.utime);
  if (order == StreamOrder::Verdict::OutOfOrder) return drops_.drop(channels_.state, DropReason::NotIncreasing, now);
  if (order == StreamOrder::Verdict::New && previous_seq >= 0) states_lost_ += incoming_state_.seq - previous_seq - 1;
  std::swap(state_msg_, incoming_state_);  // swaps the arrays: nothing allocates
  state_pending_ = true;
  state_is_new_ = state_is_new_ || order == StreamOrder::Verdict::New;
  ++states_received_;
  last_state_ns_ = now;
  if (state_stale_) {
    state_stale_ = false;
    message_ = channels_.state + " fresh again after " + std::to_string((now - stale_since_ns_) / 1'000'000) +
               " ms: resuming from the measured state (a move starts again from here)";
    spdlog::info("{}", message_);
  }
}

void ControllerNode::answerNewestState() {
  if (!state_pending_) return;
  state_pending_ = false;
  const bool is_new = state_is_new_;
  state_is_new_ = false;
  // A repeated sample (the plant resending in lockstep) gets the same answer again.
  if (is_new || commands_sent_ == 0) {
    controller_.update(toJointVector(state_msg_.position), toJointVector(state_msg_.velocity),
                       toJointVector(state_msg_.torque), state_msg_.command_seq >= 0,
                       static_cast<double>(state_msg_.utime) * 1e-6);
    command_msg_.utime = clock_.utimeAt(lcm_now_ns_);
    command_msg_.seq = command_seq_++;
    command_msg_.state_seq = state_msg_.seq;
    fill(command_msg_, controller_.command());
    last_state_seq_ = state_msg_.seq;
    noteMotionProgress();
  }
  if (command_publisher_.publish(command_msg_)) ++commands_sent_;
  handler_latency_.record(clock_.nowNs() - lcm_now_ns_);  // from the wake-up that took the state in
  if (pending_ != PendingTarget::None) replayPendingTarget();
  publishStatusIfModeChanged();
  publishStatusIfDue(lcm_now_ns_, 0);
}

void ControllerNode::publishStatusIfDue(int64_t now_ns, int64_t late_ns) {
  if (status_period_ns_ == 0 || now_ns < next_status_ns_ + late_ns) return;
  publishStatus(now_ns);
  while (next_status_ns_ <= now_ns) next_status_ns_ += status_period_ns_;  // absolute deadlines: no drift
}

int ControllerNode::checkStateFresh(int64_t now_ns) {
  const int64_t timeout_ns = msToNs(config_.controller.state_timeout_ms);
  if (last_state_ns_ < 0 || state_stale_) return -1;
  const int64_t silent_ns = now_ns - last_state_ns_;
  if (silent_ns <= timeout_ns) return static_cast<int>((timeout_ns - silent_ns) / 1'000'000) + 1;
  state_stale_ = true;
  stale_since_ns_ = last_state_ns_;
  ++state_timeouts_;
  state_order_.reset();  // a plant started again counts its seq from 0
  pending_ = PendingTarget::None;
  controller_.enterFault();
  message_ = "stale state: no " + channels_.state + " for " + std::to_string(silent_ns / 1'000'000) +
             " ms (controller.state_timeout_ms = " + std::to_string(static_cast<int>(config_.controller.state_timeout_ms)) +
             "); no commands until states come again";
  spdlog::error("{}", message_);
  publishStatus(now_ns);
  return -1;
}

bool ControllerNode::deferUntilFirstState(PendingTarget kind, const uint8_t* data, size_t size) {
  // Until a state has been answered (the first, or the first after a fault's fresh state) a target waits for
  // it; while the state is stale, targets are refused instead.
  if (controller_.hasState() || state_stale_) return false;
  pending_ = kind;
  pending_bytes_.assign(data, data + size);
  // A pause of this wake-up that came after it holds it too; one before it was for the target it replaces.
  pause_pending_ = wake_pause_.pause && target_recv_utime_ > 0 && target_recv_utime_ <= wake_pause_.recv_utime;
  // Every target type starts with the fingerprint, then utime (big-endian).
  pending_utime_ = 0;
  for (size_t i = 8; i < 16 && size >= 16; ++i) pending_utime_ = pending_utime_ << 8 | data[i];
  return true;
}

void ControllerNode::replayPendingTarget() {
  const PendingTarget kind = pending_;
  pending_ = PendingTarget::None;
  const bool paused = std::exchange(pause_pending_, false);
  if (kind == PendingTarget::Pose) onPoseTarget(pending_bytes_.data(), pending_bytes_.size());
  if (kind == PendingTarget::Joint) onJointTarget(pending_bytes_.data(), pending_bytes_.size());
  if (kind == PendingTarget::Program) onProgram(pending_bytes_.data(), pending_bytes_.size());
  if (paused) controller_.pause();
}

void ControllerNode::decide(const TargetDecision& decision, int64_t id, const char* what) {
  if (decision.accepted) {
    ++targets_accepted_;
    message_ = decision.message;
    showing_rejection_ = false;  // a new target's acceptance is what the status says now
    spdlog::info("{} target {} accepted: {}", what, id, decision.message);
  } else {
    ++targets_rejected_;
    last_rejected_id_ = id;
    last_rejection_ = decision.message;
    last_rejection_ns_ = lcm_now_ns_;
    showing_rejection_ = true;
    spdlog::warn("{} target {} rejected: {}", what, id, decision.message);
  }
  publishStatus(lcm_now_ns_);
}

std::optional<std::string> ControllerNode::refusal(std::optional<DropReason> reason, int64_t utime, const char* what) {
  if (!reason && utime < newest_target_utime_) {
    reason = DropReason::NotIncreasing;
    drops_.count(*reason);
  }
  if (!reason && state_stale_) {
    return std::string("the controller is in fault (stale ") + channels_.state + "): no target until states come again";
  }
  if (!reason) {
    newest_target_utime_ = utime;
    return std::nullopt;
  }
  const std::string kind = std::string(what) + " target";
  switch (*reason) {
    case DropReason::WrongSize:
      return kind + " has num_joints " + std::to_string(joint_target_msg_.num_joints) + ", expected 3";
    case DropReason::NonFinite: return kind + " is not finite (NaN or Inf)";
    case DropReason::OutOfRange:
      if (utime <= 0) return kind + " has utime " + std::to_string(utime) + ": it must be > 0 (the sender's clock, us)";
      return kind + " elbow " + std::to_string(pose_target_msg_.elbow) +
             " is not one of ELBOW_DEFAULT (0), ELBOW_UP (1), ELBOW_DOWN (2), ELBOW_NEAREST (3)";
    case DropReason::NotIncreasing:
      return kind + " utime " + std::to_string(utime) + " is older than the newest target's (" +
             std::to_string(newest_target_utime_) + "): a replay, or a sender whose clock is behind";
    case DropReason::Undecodable: break;
  }
  return kind + " is not valid";
}

void ControllerNode::onPoseTarget(const uint8_t* data, size_t size) {
  if (deferUntilFirstState(PendingTarget::Pose, data, size)) return;
  if (!decodeChecked(pose_target_msg_, data, size)) {
    return drops_.drop(channels_.pose_target, DropReason::Undecodable, lcm_now_ns_);
  }
  const auto& t = pose_target_msg_;
  const auto reason = check(t);
  if (reason) drops_.count(*reason);  // every copy is counted; a repeat is not decided again
  if (isRepeat(t.utime)) return publishStatus(lcm_now_ns_);
  if (const auto why = refusal(reason, t.utime, "pose")) return decide({false, *why}, t.utime, "pose");
  if (supersededByStop()) return decide({false, kSupersededByStop}, t.utime, "pose");
  const ElbowChoice elbow = elbowChoiceOfCode(t.elbow).value_or(ElbowChoice::Default);  // checked: a known code
  const TargetDecision decision = controller_.setPoseTarget({t.x, t.y, t.alpha}, elbow, t.utime);
  pauseIfPausedAfter(decision);
  decide(decision, t.utime, "pose");
}

void ControllerNode::onJointTarget(const uint8_t* data, size_t size) {
  if (deferUntilFirstState(PendingTarget::Joint, data, size)) return;
  if (!decodeChecked(joint_target_msg_, data, size)) {
    return drops_.drop(channels_.joint_target, DropReason::Undecodable, lcm_now_ns_);
  }
  const auto& t = joint_target_msg_;
  const auto reason = check(t);
  if (reason) drops_.count(*reason);
  if (isRepeat(t.utime)) return publishStatus(lcm_now_ns_);
  if (const auto why = refusal(reason, t.utime, "joint")) return decide({false, *why}, t.utime, "joint");
  if (supersededByStop()) return decide({false, kSupersededByStop}, t.utime, "joint");
  const TargetDecision decision = controller_.setJointTarget(toJointVector(t.position), t.utime);
  pauseIfPausedAfter(decision);
  decide(decision, t.utime, "joint");
}

void ControllerNode::onMotion(const uint8_t* data, size_t size, int64_t recv_utime) {
  auto& m = motion_msg_;
  if (const auto reason = decodeAndCheck(m, data, size)) return drops_.drop(channels_.motion, *reason, lcm_now_ns_);
  // A sender repeats its command until the status names it: a repeat is answered, not done again.
  if (m.utime == motion_utime_) {
    motion_ack_due_ = true;
    return;
  }
  // The status names one command: the one before this, taken in this wake-up, is answered first.
  if (motion_ack_due_) publishStatus(lcm_now_ns_);
  motion_ack_due_ = true;
  bool refused = false;
  motion_reply_ = applyMotion(m, refused);
  if (!refused && m.action == arm::motion_command_t::STOP) wake_stop_recv_utime_ = recv_utime;
  if (!refused && (m.action == arm::motion_command_t::PAUSE || m.action == arm::motion_command_t::RESUME)) {
    wake_pause_ = {m.action == arm::motion_command_t::PAUSE, recv_utime};
  }
  motion_utime_ = m.utime;
  motion_action_ = m.action;
  motion_refused_ = refused;
  newest_motion_utime_ = std::max(newest_motion_utime_, m.utime);
  if (!refused && m.action != arm::motion_command_t::SET_SPEED) message_ = motion_reply_;
  // Stops and pauses are always logged (the log is asynchronous); resumes and overrides at most once a second, so
  // that a flood of them does not fill it.
  const bool always = m.action == arm::motion_command_t::STOP || m.action == arm::motion_command_t::PAUSE;
  int64_t held_back = 0;
  if (always || motion_log_.allow(lcm_now_ns_, held_back)) {
    spdlog::log(refused ? spdlog::level::warn : spdlog::level::info, "{} {}{}: {}{}", motionActionName(m.action),
                m.utime, refused ? " refused" : "", motion_reply_,
                held_back > 0 ? fmt::format(" ({} more resumes or overrides since)", held_back) : std::string());
  }
  last_motion_state_ = controller_.motionState();
}

std::string ControllerNode::applyMotion(const arm::motion_command_t& m, bool& refused) {
  refused = false;
  switch (m.action) {
    case arm::motion_command_t::STOP:
      pause_pending_ = false;
      if (pending_ != PendingTarget::None) {
        // A target waiting for the first state must not start after a stop, nor a copy of it sent again.
        pending_ = PendingTarget::None;
        newest_target_utime_ = std::max(newest_target_utime_, pending_utime_);
        return "stop: the target waiting for the first ARM_STATE is dropped";
      }
      return controller_.stop();  // never refused, whatever its utime: stopping is always safe
    case arm::motion_command_t::PAUSE:
      if (pending_ != PendingTarget::None) {
        pause_pending_ = true;  // the target waiting for the first state will start paused
        return "pause: the target waiting for the first ARM_STATE will start paused";
      }
      return controller_.pause();
    default: break;
  }
  if (m.utime < newest_motion_utime_) {
    drops_.count(DropReason::NotIncreasing);
    refused = true;
    return std::string(motionActionName(m.action)) + " utime " + std::to_string(m.utime) +
           " is older than the newest motion command's (" + std::to_string(newest_motion_utime_) +
           "): a replay, or a sender whose clock is behind";
  }
  if (m.action == arm::motion_command_t::RESUME) {
    pause_pending_ = false;
    return controller_.resume();
  }
  const TargetDecision decision = controller_.setSpeedOverride(m.speed);
  refused = !decision.accepted;
  return decision.message;
}

void ControllerNode::noteMotionProgress() {
  if (controller_.targetsDropped() != target_drops_seen_) {
    target_drops_seen_ = controller_.targetsDropped();
    message_ = "the target is dropped: it cannot go on from where the arm is: " + controller_.dropReason();
    spdlog::warn("{}", message_);
  }
  const MotionState now = controller_.motionState();
  if (now == last_motion_state_) return;
  if (last_motion_state_ == MotionState::Stopping && controller_.targetKind() == TargetKind::None) {
    const Pose2d tool = controller_.toolPose();
    message_ = fmt::format("stopped: holding at x {:.4f} m, y {:.4f} m, alpha {:.4f} rad", tool.x, tool.y, tool.alpha);
  } else if (now == MotionState::Paused) {
    message_ = fmt::format("paused at {:.0f}% of the move; resume plays on along the same path",
                           controller_.trajectoryProgress() * 100.0);
  }
  last_motion_state_ = now;
}

void ControllerNode::onProgram(const uint8_t* data, size_t size) {
  if (deferUntilFirstState(PendingTarget::Program, data, size)) return;
  if (!decodeChecked(program_msg_, data, size)) return drops_.drop(channels_.program, DropReason::Undecodable, lcm_now_ns_);
  const auto& p = program_msg_;
  int count = 0;
  const auto unfit = toProgramMoves(p, program_moves_, count);
  if (unfit) drops_.count(unfit->reason);
  if (isRepeat(p.utime)) return publishStatus(lcm_now_ns_);
  if (unfit) return decide({false, unfit->message}, p.utime, "program");
  if (const auto why = refusal(std::nullopt, p.utime, "program")) return decide({false, *why}, p.utime, "program");
  if (supersededByStop()) return decide({false, kSupersededByStop}, p.utime, "program");
  const TargetDecision decision = controller_.setProgram(program_moves_.data(), count, p.utime);
  if (decision.accepted) program_name_ = p.name;
  pauseIfPausedAfter(decision);
  decide(decision, p.utime, "program");
}

bool ControllerNode::isRepeat(int64_t id) const {
  // Senders repeat a target until they see it acknowledged: a repeat is not a new move, even when the target it
  // repeats has since been stopped, reached or replaced.
  return (newest_target_utime_ > 0 && id == newest_target_utime_) || (targets_rejected_ > 0 && id == last_rejected_id_);
}

bool ControllerNode::supersededByStop() const {
  // Taken in with the newest of its wake-up, after the motion commands: one that reached this host before a stop of
  // the same wake-up did must not start after it (the same microsecond: the stop wins).
  return target_recv_utime_ > 0 && target_recv_utime_ <= wake_stop_recv_utime_;
}

void ControllerNode::pauseIfPausedAfter(const TargetDecision& decision) {
  // A pause that reached this host after the target, in the same wake-up, was done before the target was taken:
  // it applies to the target (unless a resume came after it).
  if (decision.accepted && wake_pause_.pause && target_recv_utime_ > 0 && target_recv_utime_ <= wake_pause_.recv_utime) {
    motion_reply_ = controller_.pause();
  }
}

ControllerMode ControllerNode::displayedMode(int64_t now_ns) const {
  const int64_t display_ns = static_cast<int64_t>(config_.controller.rejected_display_s * 1e9);
  if (controller_.mode() == ControllerMode::Fault) return ControllerMode::Fault;
  if (showing_rejection_ && now_ns - last_rejection_ns_ < display_ns) return ControllerMode::Rejected;
  return controller_.mode();
}

void ControllerNode::publishStatusIfModeChanged() {
  if (!status_published_ || displayedMode(lcm_now_ns_) != last_published_mode_ ||
      controller_.motionState() != last_published_motion_state_) {
    publishStatus(lcm_now_ns_);
  }
}

void ControllerNode::publishStatus(int64_t now_ns) {
  motion_ack_due_ = false;
  const ControllerMode mode = displayedMode(now_ns);
  auto& s = status_msg_;
  s.utime = clock_.utimeAt(now_ns);
  s.mode = toString(mode);
  s.message = mode == ControllerMode::Rejected ? last_rejection_ : message_;
  // Before the very first state only: in a stale fault the message says why.
  if (states_received_ == 0) s.message = "waiting for " + channels_.state;
  switch (controller_.targetKind()) {
    case TargetKind::None: s.target_type = arm::controller_status_t::TARGET_NONE; break;
    case TargetKind::Pose: s.target_type = arm::controller_status_t::TARGET_POSE; break;
    case TargetKind::Joint: s.target_type = arm::controller_status_t::TARGET_JOINT; break;
    case TargetKind::Program: s.target_type = arm::controller_status_t::TARGET_PROGRAM; break;
  }
  s.target_utime = controller_.targetKind() == TargetKind::None ? 0 : controller_.targetId();
  const Pose2d target = controller_.targetPose();
  s.target_pose[0] = target.x;
  s.target_pose[1] = target.y;
  s.target_pose[2] = target.alpha;
  s.target_elbow = controller_.targetElbow() == Elbow::Up ? arm::pose_target_t::ELBOW_UP : arm::pose_target_t::ELBOW_DOWN;
  s.last_rejected_utime = last_rejected_id_;
  s.last_rejection = last_rejection_;
  s.num_joints = kNumJoints;
  assign(s.target_q, controller_.targetJoints());
  assign(s.q_ref, controller_.qRef());
  assign(s.q, controller_.q());
  assign(s.q_error, controller_.qRef() - controller_.q());
  assign(s.torque, controller_.torque());
  const Pose2d tool = controller_.toolPose();
  s.tool_pose[0] = tool.x;
  s.tool_pose[1] = tool.y;
  s.tool_pose[2] = tool.alpha;
  const bool has_target = controller_.targetKind() != TargetKind::None;
  s.pose_error[0] = has_target ? target.x - tool.x : 0.0;
  s.pose_error[1] = has_target ? target.y - tool.y : 0.0;
  s.pose_error[2] = has_target ? wrapToPi(target.alpha - tool.alpha) : 0.0;
  s.position_error_m = std::hypot(s.pose_error[0], s.pose_error[1]);
  s.trajectory_progress = controller_.trajectoryProgress();
  s.path_space = !has_target                                     ? arm::controller_status_t::PATH_NONE
                 : controller_.pathSpace() == PathSpace::Pose ? arm::controller_status_t::PATH_POSE
                                                              : arm::controller_status_t::PATH_JOINT;
  for (int i = 0; i < 3; ++i) {
    s.path_start[i] = has_target ? controller_.currentPiece().start()[i] : 0.0;
    s.path_goal[i] = has_target ? controller_.currentPiece().end()[i] : 0.0;
  }
  const PathPiece& piece = controller_.currentPiece();
  s.path_curved = has_target && piece.kind() != PathPiece::Kind::Line ? 1 : 0;
  const Eigen::Vector3d mid = piece.point(0.5 * piece.length());
  for (int i = 0; i < 3; ++i) s.path_mid[i] = has_target ? mid[i] : 0.0;
  s.motion_state = toString(controller_.motionState());
  s.speed_override = controller_.speedOverride();
  s.speed_rate = controller_.speedRate();
  s.motion_utime = motion_utime_;
  s.motion_action = motion_action_;
  s.motion_refused = motion_refused_ ? 1 : 0;
  s.motion_reply = motion_reply_;
  const bool program = controller_.targetKind() == TargetKind::Program;
  if (program) {
    s.program_name = program_name_;  // into the message's own capacity
  } else {
    s.program_name.clear();
  }
  s.program_move = program ? controller_.moveIndex() + 1 : 0;
  s.program_moves = program ? controller_.moveCount() : 0;
  s.states_received = states_received_;
  s.commands_sent = commands_sent_;
  s.targets_accepted = targets_accepted_;
  s.targets_rejected = targets_rejected_;
  s.states_lost = states_lost_;
  s.state_timeouts = state_timeouts_;
  drops_.report(s);
  s.handler_latency_p50_us = toUs(handler_latency_.percentile_ns(0.50));
  s.handler_latency_p99_us = toUs(handler_latency_.percentile_ns(0.99));
  s.handler_latency_max_us = toUs(handler_latency_.max_ns());
  s.handler_count = handler_latency_.count();
  fillAuthStatus(s, bus_.auth());
  status_publisher_.publish(s);
  if (mode != last_published_mode_ || !status_published_) {
    spdlog::info("mode {}{}{}", s.mode, s.message.empty() ? "" : ": ", s.message);
  }
  last_published_mode_ = mode;
  last_published_motion_state_ = controller_.motionState();
  status_published_ = true;
}

void ControllerNode::startStatusSchedule(int64_t now_ns) {
  status_period_ns_ = static_cast<int64_t>(std::llround(1e9 / config_.controller.status_rate_hz));
  next_status_ns_ = now_ns;
}

int ControllerNode::onWake(int64_t now_ns) {
  // Before the states that woke it: a stopped controller sees its own silence first. A status waits a loop
  // period past due for a state to send it after; no timer of its own wakes the loop.
  const int fresh_ms = checkStateFresh(now_ns);
  const auto late_ns = static_cast<int64_t>(std::llround(config_.loop.period_s() * 1e9));
  publishStatusIfDue(now_ns, late_ns);
  const int status_ms = static_cast<int>((next_status_ns_ + late_ns - now_ns + 999'999) / 1'000'000);
  return fresh_ms < 0 ? status_ms : std::min(fresh_ms, status_ms);
}

int ControllerNode::run(int stop_fd) {
  startStatusSchedule(clock_.nowNs());
  spdlog::info("arm-controller: listening on {}, commanding on {}", channels_.state, channels_.command);
  EventLoop loop(clock_);
  loop.onWake([this](int64_t now) { return onWake(now); });
  // The states drive the controller: in its own loop a fresh one is answered at once (a test driving the steps
  // takes in all that waits).
  bus_.setCatchUpAge(config_.loop.catchUpAgeUs());
  loop.watch(bus_, [this](int64_t now) { handleLcm(now); });
  const int status = loop.run(stop_fd);
  spdlog::info("arm-controller: stopping; {} states received, {} commands sent, {} targets accepted, {} rejected, "
               "{} messages dropped, {} states lost, {} state timeouts, {} handler failures", states_received_,
               commands_sent_, targets_accepted_, targets_rejected_, drops_.counters().total(), states_lost_,
               state_timeouts_, bus_.handlerFailures());
  spdlog::info("arm-controller: state to command {}", describeLatency(handler_latency_));
  return status;
}

}  // namespace arm
