#include "motion_commands.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>

#include "arm_lcm/message_checks.hpp"

namespace arm {

MotionCommands::MotionCommands(const Channels& channels, MotionController& controller, TargetIntake& intake,
                               ReflexGuard& reflexes, DropReporter& drops)
    : channels_(channels), controller_(controller), intake_(intake), reflexes_(reflexes), drops_(drops) {}

MotionCommands::Outcome MotionCommands::take(const uint8_t* data, size_t size, int64_t recv_utime, int64_t now_ns) {
  auto& m = msg_;
  answer_first_ = false;
  if (const auto reason = decodeAndCheck(m, data, size)) {
    drops_.drop(channels_.motion, *reason, now_ns);
    return Outcome::Nothing;
  }
  // A sender repeats its command until the status names it: a repeat is answered, not done again.
  if (m.utime == utime_) {
    ack_due_ = true;
    return Outcome::Repeat;
  }
  answer_first_ = ack_due_;
  recv_utime_ = recv_utime;
  return Outcome::Taken;
}

void MotionCommands::commit(int64_t now_ns) {
  const auto& m = msg_;
  ack_due_ = true;
  bool refused = false;
  reply_ = apply(m, refused);
  if (!refused && m.action == arm::motion_command_t::STOP) intake_.noteStop(recv_utime_);
  if (!refused && (m.action == arm::motion_command_t::PAUSE || m.action == arm::motion_command_t::RESUME)) {
    intake_.notePauseOrResume(m.action == arm::motion_command_t::PAUSE, recv_utime_);
  }
  utime_ = m.utime;
  action_ = m.action;
  refused_ = refused;
  newest_utime_ = std::max(newest_utime_, m.utime);
  // Stops and pauses are always logged (the log is asynchronous); resumes and overrides at most once a second, so
  // that a flood of them does not fill it.
  const bool always = m.action == arm::motion_command_t::STOP || m.action == arm::motion_command_t::PAUSE;
  int64_t held_back = 0;
  if (always || log_.allow(now_ns, held_back)) {
    spdlog::log(refused ? spdlog::level::warn : spdlog::level::info, "{} {}{}: {}{}", motionActionName(m.action),
                m.utime, refused ? " refused" : "", reply_,
                held_back > 0 ? fmt::format(" ({} more resumes or overrides since)", held_back) : std::string());
  }
}

std::string MotionCommands::apply(const arm::motion_command_t& m, bool& refused) {
  refused = false;
  switch (m.action) {
    case arm::motion_command_t::STOP:
      // A target waiting for the first state must not start after a stop, nor a copy of it sent again.
      if (intake_.dropDeferred()) return "stop: the target waiting for the first ARM_STATE is dropped";
      return controller_.stop();  // never refused, whatever its utime: stopping is always safe
    case arm::motion_command_t::PAUSE:
      if (intake_.pauseDeferred()) return "pause: the target waiting for the first ARM_STATE will start paused";
      return controller_.pause();
    default: break;
  }
  if (m.utime < newest_utime_) {
    drops_.count(DropReason::NotIncreasing);
    refused = true;
    return std::string(motionActionName(m.action)) + " utime " + std::to_string(m.utime) +
           " is older than the newest motion command's (" + std::to_string(newest_utime_) +
           "): a replay, or a sender whose clock is behind";
  }
  if (m.action == arm::motion_command_t::RECOVER) return recover(refused);
  if (m.action == arm::motion_command_t::RESUME) {
    intake_.clearDeferredPause();
    return controller_.resume();
  }
  const TargetDecision decision = controller_.setSpeedOverride(m.speed);
  refused = !decision.accepted;
  return decision.message;
}

std::string MotionCommands::recover(bool& refused) {
  const ReflexResult tripped = reflexes_.result();
  const char* reaction = reactionName(reflexes_.reaction().reaction());
  switch (reflexes_.recover()) {
    case Recovery::NothingToRecover: return "recover: no reflex to recover from";
    case Recovery::StillMoving:
      refused = true;
      return fmt::format("recover refused: a joint moves at {:.3g} rad/s, above rest ({:.3g} rad/s): the {} reflex "
                         "stays until the arm is at rest",
                         reflexes_.recoveryValue(), reflexes_.settings().reaction.rest_velocity_rad_s,
                         reflexName(tripped.reflex));
    case Recovery::StillInContact:
      refused = true;
      return fmt::format("recover refused: an external torque of {:.3g} N m is above its contact threshold: the {} "
                         "reflex stays until the contact is gone",
                         reflexes_.recoveryValue(), reflexName(tripped.reflex));
    case Recovery::StillHeld:
      refused = true;
      return fmt::format("recover refused: the plant or bridge still holds the arm on its own reflex (see its status): "
                         "the {} reflex stays until it lets go",
                         reflexName(tripped.reflex));
    case Recovery::Recovered: break;
  }
  controller_.abandon();
  return fmt::format("recovered from the {} reflex ({}): holding where the arm is; targets are taken again",
                     reflexName(tripped.reflex), reaction);
}

}  // namespace arm
