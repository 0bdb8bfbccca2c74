#pragma once
// Writes ARM_CONTROLLER_STATUS: the mode as shown (the logic's, "fault" while a reflex is latched, or "rejected" for
// controller.rejected_display_s after a refused target), the reflex and the external torque estimate, the message, the active target and path, the last motion command's answer and the counters.
// Owns the status message (kept from publish to publish, so a warm one does not allocate) and what its message
// says, as a code: the text is made here, when the status is published. Before the first state the message reads
// "waiting for ARM_STATE", whatever was noted.
#include <arm/controller_status_t.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "arm_config/config.hpp"
#include "arm_lcm/channels.hpp"
#include "arm_lcm/drop_reporter.hpp"
#include "arm_lcm/lcm_bus.hpp"
#include "arm_loop/latency_histogram.hpp"
#include "arm_loop/loop_clock.hpp"
#include "motion_commands.hpp"
#include "motion_controller.hpp"
#include "reflex_guard.hpp"
#include "target_intake.hpp"

namespace arm {

// The mode the status shows.
enum class StatusMode { Idle, Moving, Holding, Rejected, Fault };
const char* toString(StatusMode mode);

// The node's counts of the state stream and its commands.
struct ControllerCounters {
  int64_t states_received = 0;
  int64_t commands_sent = 0;
  int64_t states_lost = 0;
  int64_t state_timeouts = 0;
};

class ControllerStatus {
 public:
  // What the status reads from; each outlives the writer.
  struct Sources {
    const MotionController& controller;
    const TargetIntake& intake;
    const MotionCommands& motion;
    const ReflexGuard& reflexes;
    const DropReporter& drops;
    const LatencyHistogram& handler_latency;
    const ControllerCounters& counters;
  };
  ControllerStatus(const SystemConfig& config, const Channels& channels, LcmBus& bus, const LoopClock& clock,
                   const Sources& sources);

  // What the message says from now on.
  void noteWords(const std::string& words);  // a target's acceptance, or a motion command's reply
  void noteStateStale(int64_t silent_ms);
  void noteStateFreshAgain(int64_t stale_ms);
  void noteReflex() { note_ = Note::Reflex; }  // the guard's latched reflex
  void noteDecision(const TargetDecisionRecord& decision, int64_t now_ns);
  // After a tick: a dropped target, or a stop or pause come to rest, says so.
  void noteMotionProgress();
  // The motion state a motion command left, so that noteMotionProgress() sees only what the tick changed.
  void noteMotionCommand() { last_motion_state_ = sources_.controller.motionState(); }
  // The message now, in words (for the log beside the status).
  std::string_view words();

  StatusMode displayedMode(int64_t now_ns) const;
  // Whether the mode shown or the motion state changed since the last status (or none was published yet).
  bool changed(int64_t now_ns) const;
  void publish(int64_t now_ns);

 private:
  enum class Note { None, Words, StateStale, StateFreshAgain, TargetDropped, Stopped, Paused, Reflex };

  int64_t rejected_display_ns_;  // controller.rejected_display_s
  int state_timeout_ms_;         // controller.state_timeout_ms, for the stale state's words
  Channels channels_;
  LcmBus& bus_;
  const LoopClock& clock_;
  Sources sources_;
  Publisher<arm::controller_status_t> publisher_;
  arm::controller_status_t msg_;
  std::string waiting_text_;  // before the first state

  Note note_ = Note::None;
  std::string note_words_;
  int64_t note_ms_ = 0;           // StateStale, StateFreshAgain
  Pose2d note_pose_;              // Stopped: where it holds
  double note_progress_ = 0.0;    // Paused: how far along the move
  std::array<char, 1024> note_text_{};
  size_t note_length_ = 0;

  // The last refused target, shown for rejected_display_s unless a target is accepted meanwhile.
  TargetDecisionRecord rejection_;
  bool rejection_stale_text_ = false;  // its words are to be made at the next publish
  std::string rejection_text_;
  int64_t rejection_ns_ = 0;
  bool showing_rejection_ = false;

  int64_t drops_seen_ = 0;
  MotionState last_motion_state_ = MotionState::Running;
  MotionState last_published_motion_state_ = MotionState::Running;
  StatusMode last_published_mode_ = StatusMode::Idle;
  bool published_ = false;
};

}  // namespace arm
