#include "target_intake.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "arm_lcm/message_checks.hpp"
#include "arm_lcm/message_conversions.hpp"
#include "arm_lcm/status_checks.hpp"
#include "excitation_from_message.hpp"
#include "program_message.hpp"

namespace arm {

const char* targetKindName(TargetKind kind) {
  switch (kind) {
    case TargetKind::Pose: return "pose";
    case TargetKind::Joint: return "joint";
    case TargetKind::Program: return "program";
    case TargetKind::Excitation: return "excitation";
    case TargetKind::None: break;
  }
  return "no";
}

std::string describe(const TargetDecisionRecord& d, const std::string& state_channel) {
  const std::string kind = std::string(targetKindName(d.kind)) + " target";
  switch (d.refusal) {
    case Refusal::None:
    case Refusal::Described: return d.text;
    case Refusal::WrongSize: return kind + " has num_joints " + std::to_string(d.detail) + ", expected 3";
    case Refusal::NonFinite: return kind + " is not finite (NaN or Inf)";
    case Refusal::UtimeNotPositive:
      return kind + " has utime " + std::to_string(d.detail) + ": it must be > 0 (the sender's clock, us)";
    case Refusal::UnknownElbow:
      return kind + " elbow " + std::to_string(d.detail) +
             " is not one of ELBOW_DEFAULT (0), ELBOW_UP (1), ELBOW_DOWN (2), ELBOW_NEAREST (3)";
    case Refusal::NotIncreasing:
      return kind + " utime " + std::to_string(d.id) + " is older than the newest target's (" +
             std::to_string(d.detail) + "): a replay, or a sender whose clock is behind";
    case Refusal::StateStale:
      return "the controller is in fault (stale " + state_channel + "): no target until states come again";
    case Refusal::ReflexLatched:
      return std::string("the ") + reflexName(static_cast<Reflex>(d.detail)) +
             " reflex stopped the arm: no target until it is recovered (armctl recover)";
    case Refusal::SupersededByStop: return "a stop came after it: the target is not taken";
    case Refusal::Invalid: break;
  }
  return kind + " is not valid";
}

TargetIntake::TargetIntake(const Channels& channels, MotionController& controller, DropReporter& drops)
    : channels_(channels), controller_(controller), drops_(drops) {}

void TargetIntake::startWake() {
  // Arrival order matters only among the messages of one wake-up (motion commands are read in order, targets are
  // taken in after them): what came before is settled, so a wall clock stepped since cannot confuse it.
  wake_stop_recv_utime_ = 0;
  wake_pause_ = {};
}

TargetIntake::Outcome TargetIntake::take(TargetKind kind, const uint8_t* data, size_t size, int64_t recv_utime,
                                         int64_t now_ns, bool stale, Reflex reflex) {
  if (recv_utime >= 0) target_recv_utime_ = recv_utime;  // a replay keeps the arrival of the last one taken
  pause_due_ = false;
  if (defer(kind, data, size, stale)) return Outcome::Nothing;
  if (!decode(kind, data, size)) {
    const std::string& channel = kind == TargetKind::Pose         ? channels_.pose_target
                                 : kind == TargetKind::Joint      ? channels_.joint_target
                                 : kind == TargetKind::Excitation ? channels_.excitation
                                                                  : channels_.program;
    drops_.drop(channel, DropReason::Undecodable, now_ns);
    return Outcome::Nothing;
  }
  const int64_t id = utimeOf(kind);
  int64_t detail = 0;
  DropReason reason = DropReason::Undecodable;
  Refusal refusal = check(kind, detail, reason);
  if (refusal != Refusal::None) drops_.count(reason);  // every copy is counted; a repeat is not decided again
  if (isRepeat(id)) return Outcome::Repeat;
  if (refusal == Refusal::None && id < newest_target_utime_) {
    drops_.count(DropReason::NotIncreasing);
    refusal = Refusal::NotIncreasing;
    detail = newest_target_utime_;
  }
  if (refusal == Refusal::None && stale) refusal = Refusal::StateStale;
  if (refusal == Refusal::None && reflex != Reflex::None) {
    refusal = Refusal::ReflexLatched;
    detail = static_cast<int64_t>(reflex);
  }
  if (refusal != Refusal::None) return decide(kind, id, false, refusal, detail, program_unfit_);
  newest_target_utime_ = id;
  if (supersededByStop()) return decide(kind, id, false, Refusal::SupersededByStop, 0, program_unfit_);
  const TargetDecision decision = apply(kind);
  if (decision.accepted && kind == TargetKind::Program) program_name_ = program_msg_.name;
  if (decision.accepted && kind == TargetKind::Excitation) program_name_ = excitation_msg_.name;
  // A pause that reached this host after the target, in the same wake-up, was done before the target was taken:
  // it applies to the target (unless a resume came after it).
  pause_due_ = decision.accepted && pausedAfter();
  return decide(kind, id, decision.accepted, decision.accepted ? Refusal::None : Refusal::Described, 0, decision.message);
}

bool TargetIntake::decode(TargetKind kind, const uint8_t* data, size_t size) {
  switch (kind) {
    case TargetKind::Pose: return decodeChecked(pose_msg_, data, size);
    case TargetKind::Joint: return decodeChecked(joint_msg_, data, size);
    case TargetKind::Program: return decodeChecked(program_msg_, data, size);
    case TargetKind::Excitation: return decodeChecked(excitation_msg_, data, size);
    case TargetKind::None: break;
  }
  return false;
}

int64_t TargetIntake::utimeOf(TargetKind kind) const {
  switch (kind) {
    case TargetKind::Pose: return pose_msg_.utime;
    case TargetKind::Joint: return joint_msg_.utime;
    case TargetKind::Excitation: return excitation_msg_.utime;
    case TargetKind::Program:
    case TargetKind::None: break;
  }
  return program_msg_.utime;
}

Refusal TargetIntake::check(TargetKind kind, int64_t& detail, DropReason& reason) {
  if (kind == TargetKind::Program) {
    const auto unfit = toProgramMoves(program_msg_, program_moves_, program_count_);
    if (!unfit) return Refusal::None;
    reason = unfit->reason;
    program_unfit_ = unfit->message;
    return Refusal::Described;
  }
  if (kind == TargetKind::Excitation) {
    const auto unfit = toFourierTrajectory(excitation_msg_, excitation_);
    if (!unfit) return Refusal::None;
    reason = unfit->reason;
    program_unfit_ = unfit->message;
    return Refusal::Described;
  }
  const std::optional<DropReason> found = kind == TargetKind::Pose ? arm::check(pose_msg_) : arm::check(joint_msg_);
  if (!found) return Refusal::None;
  reason = *found;
  const int64_t utime = utimeOf(kind);
  switch (*found) {
    case DropReason::WrongSize: detail = joint_msg_.num_joints; return Refusal::WrongSize;
    case DropReason::NonFinite: return Refusal::NonFinite;
    case DropReason::OutOfRange:
      if (utime <= 0) {
        detail = utime;
        return Refusal::UtimeNotPositive;
      }
      detail = pose_msg_.elbow;
      return Refusal::UnknownElbow;
    case DropReason::NotIncreasing:
    case DropReason::Undecodable: break;
  }
  return Refusal::Invalid;
}

TargetDecision TargetIntake::apply(TargetKind kind) {
  const int64_t id = utimeOf(kind);
  if (kind == TargetKind::Program) return controller_.setProgram(program_moves_.data(), program_count_, id);
  if (kind == TargetKind::Excitation) return controller_.setExcitation(excitation_, id);
  if (kind == TargetKind::Joint) return controller_.setJointTarget(toJointVector(joint_msg_.position), id);
  const auto& t = pose_msg_;
  const ElbowChoice elbow = elbowChoiceOfCode(t.elbow).value_or(ElbowChoice::Default);  // checked: a known code
  return controller_.setPoseTarget({t.x, t.y, t.alpha}, elbow, id);
}

TargetIntake::Outcome TargetIntake::decide(TargetKind kind, int64_t id, bool accepted, Refusal refusal, int64_t detail,
                                           const std::string& text) {
  decision_.kind = kind;
  decision_.id = id;
  decision_.accepted = accepted;
  decision_.refusal = refusal;
  decision_.detail = detail;
  if (refusal == Refusal::None || refusal == Refusal::Described) {
    decision_.text = text;
  } else {
    decision_.text.clear();
  }
  if (accepted) {
    ++accepted_;
    spdlog::info("{} target {} accepted: {}", targetKindName(kind), id, decision_.text);
  } else {
    ++rejected_;
    last_rejected_id_ = id;
    spdlog::warn("{} target {} rejected: {}", targetKindName(kind), id, describe(decision_, channels_.state));
  }
  return Outcome::Decided;
}

bool TargetIntake::isRepeat(int64_t id) const {
  // Senders repeat a target until they see it acknowledged: a repeat is not a new move, even when the target it
  // repeats has since been stopped, reached or replaced.
  return (newest_target_utime_ > 0 && id == newest_target_utime_) || (rejected_ > 0 && id == last_rejected_id_);
}

bool TargetIntake::supersededByStop() const {
  // Taken in with the newest of its wake-up, after the motion commands: one that reached this host before a stop of
  // the same wake-up did must not start after it (the same microsecond: the stop wins).
  return target_recv_utime_ > 0 && target_recv_utime_ <= wake_stop_recv_utime_;
}

bool TargetIntake::pausedAfter() const {
  return wake_pause_.pause && target_recv_utime_ > 0 && target_recv_utime_ <= wake_pause_.recv_utime;
}

bool TargetIntake::defer(TargetKind kind, const uint8_t* data, size_t size, bool stale) {
  // Until a state has been answered (the first, or the first after a fault's fresh state) a target waits for it.
  if (controller_.hasState() || stale) return false;
  deferred_kind_ = kind;
  deferred_bytes_.assign(data, data + size);
  // A pause of this wake-up that came after it holds it too; one before it was for the target it replaces.
  deferred_paused_ = pausedAfter();
  deferred_utime_ = decode(kind, data, size) ? utimeOf(kind) : 0;  // undecodable: dropped when it is replayed
  return true;
}

TargetIntake::Outcome TargetIntake::replayDeferred(int64_t now_ns) {
  const TargetKind kind = std::exchange(deferred_kind_, TargetKind::None);
  replay_paused_ = std::exchange(deferred_paused_, false);
  return take(kind, deferred_bytes_.data(), deferred_bytes_.size(), -1, now_ns, false);
}

bool TargetIntake::dropDeferred() {
  deferred_paused_ = false;
  if (deferred_kind_ == TargetKind::None) return false;
  deferred_kind_ = TargetKind::None;
  newest_target_utime_ = std::max(newest_target_utime_, deferred_utime_);
  return true;
}

bool TargetIntake::pauseDeferred() {
  if (deferred_kind_ == TargetKind::None) return false;
  deferred_paused_ = true;
  return true;
}

}  // namespace arm
