#pragma once
// The operator's motion commands (ARM_MOTION: stop, pause, resume, speed override, recover), every one taken in, in
// order.
// Owns the command last taken, which the status acknowledges by its utime, and the reply to it. A repeat (the same
// utime) is answered, not done again; resumes, overrides and recovers older than the newest are refused, stops
// and pauses never; a recover is refused too while its reflex's cause is there (ReflexGuard::recover). Before the first state a stop drops the target waiting for it and a pause makes it start paused.
#include <arm/motion_command_t.hpp>

#include <cstdint>
#include <string>

#include "arm_lcm/channels.hpp"
#include "arm_lcm/drop_reporter.hpp"
#include "arm_loop/logging.hpp"
#include "motion_controller.hpp"
#include "reflex_guard.hpp"
#include "target_intake.hpp"

namespace arm {

class MotionCommands {
 public:
  MotionCommands(const Channels& channels, MotionController& controller, TargetIntake& intake, ReflexGuard& reflexes,
                 DropReporter& drops);

  enum class Outcome {
    Nothing,  // dropped: undecodable or not fit
    Repeat,   // the command taken last, again: its answer is due
    Taken,    // a new command, done
  };
  // The status names one command: when answerFirst() is set after take(), an earlier command of this wake-up was
  // not answered yet, and the caller answers it (publishes a status) before it calls commit().
  Outcome take(const uint8_t* data, size_t size, int64_t recv_utime, int64_t now_ns);
  bool answerFirst() const { return answer_first_; }
  void commit(int64_t now_ns);
  // The reply, as the status shows it: the status message too, unless it was refused or an override.
  bool changesMessage() const { return !refused_ && action_ != arm::motion_command_t::SET_SPEED; }
  // A pause that came after the target just accepted, in the same wake-up, applies to it.
  void pauseAfterTarget() { reply_ = controller_.pause(); }
  // The status answered the commands taken so far.
  void answered() { ack_due_ = false; }
  bool ackDue() const { return ack_due_; }

  int64_t utime() const { return utime_; }
  int8_t action() const { return action_; }
  bool refused() const { return refused_; }
  const std::string& reply() const { return reply_; }

 private:
  std::string apply(const arm::motion_command_t& command, bool& refused);
  std::string recover(bool& refused);

  Channels channels_;
  MotionController& controller_;
  TargetIntake& intake_;
  ReflexGuard& reflexes_;
  DropReporter& drops_;
  arm::motion_command_t msg_;
  int64_t newest_utime_ = 0;
  int64_t utime_ = 0;
  int8_t action_ = 0;
  bool refused_ = false;
  std::string reply_;
  bool ack_due_ = false;  // a command was taken in: the status answers it at the end of the wake-up
  bool answer_first_ = false;
  int64_t recv_utime_ = 0;  // when the command being taken reached this host
  RateLimiter log_{1'000'000'000};
};

}  // namespace arm
