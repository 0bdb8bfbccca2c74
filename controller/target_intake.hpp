#pragma once
// Takes in pose targets, joint targets, programs and excitations through one sequence: wait for the first state, decode,
// check, answer a repeat, refuse (its check, an older utime, a stale state, a stop after it), hand it to the
// MotionController, and apply a pause that came after it. Owns the target messages, the one target waiting for the
// first state (latest wins), the newest target's utime, and the order of this wake-up's stop and pause.
// Before the first state every target waits for it; while the state is stale, targets are refused instead.
#include <arm/joint_target_t.hpp>
#include <arm/pose_target_t.hpp>
#include <arm/excitation_t.hpp>
#include <arm/program_t.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "arm_lcm/channels.hpp"
#include "arm_lcm/drop_reporter.hpp"
#include "motion_controller.hpp"
#include "reflexes.hpp"

namespace arm {

// Why a target was refused; its text is made where it is shown (describe()).
enum class Refusal {
  None,              // accepted
  WrongSize,         // detail: the num_joints that came
  NonFinite,
  UtimeNotPositive,  // detail: the utime
  UnknownElbow,      // detail: the elbow code
  NotIncreasing,     // detail: the newest target's utime
  StateStale,
  ReflexLatched,     // detail: the Reflex that tripped
  SupersededByStop,  // it reached this host before a stop of the same wake-up
  Invalid,           // a check with no words of its own
  Described,         // text: the program's check or the controller's plan says why
};

// One decision on a target, for the status and the log.
struct TargetDecisionRecord {
  TargetKind kind = TargetKind::None;  // Pose, Joint, Program or Excitation
  int64_t id = 0;                      // the target's utime
  bool accepted = false;
  Refusal refusal = Refusal::None;
  int64_t detail = 0;
  std::string text;  // the controller's words on an accepted target, or a Described refusal's
};
// The decision in words: how the target will be reached, or why it is refused.
std::string describe(const TargetDecisionRecord& decision, const std::string& state_channel);
const char* targetKindName(TargetKind kind);  // "pose", "joint", "program", "excitation"

class TargetIntake {
 public:
  // What became of a target, for the node to answer.
  enum class Outcome {
    Nothing,   // dropped (undecodable, counted) or waiting for the first state: no answer
    Repeat,    // a copy of the newest target or of the last refused one: the status answers it again
    Decided,   // decision() says what was decided; the status answers it
  };

  TargetIntake(const Channels& channels, MotionController& controller, DropReporter& drops);

  // Each wake-up starts with no stop or pause of its own.
  void startWake();
  // This wake-up's stop, and its last pause or resume, with when each reached this host.
  void noteStop(int64_t recv_utime) { wake_stop_recv_utime_ = recv_utime; }
  void notePauseOrResume(bool pause, int64_t recv_utime) { wake_pause_ = {pause, recv_utime}; }

  // A target as it arrived; `stale` says ARM_STATE has gone silent, `reflex` which reflex is latched (None if none).
  // The caller answers the outcome; when pauseDue() is set, a pause of this wake-up came after the accepted target
  // and applies to it.
  Outcome take(TargetKind kind, const uint8_t* data, size_t size, int64_t recv_utime, int64_t now_ns, bool stale,
               Reflex reflex = Reflex::None);
  bool pauseDue() const { return pause_due_; }

  // The target waiting for the first state, once a state has been answered: taken in as if it came now. When
  // it returns with deferredPauseDue(), it was paused while it waited: pause it once its outcome is answered.
  bool hasDeferred() const { return deferred_kind_ != TargetKind::None; }
  Outcome replayDeferred(int64_t now_ns);
  bool deferredPauseDue() const { return replay_paused_; }
  // A stop drops the waiting target (and a copy of it sent again is a repeat); a pause makes it start paused, a
  // resume or a stop undoes that. A fault drops it.
  bool dropDeferred();
  bool pauseDeferred();
  void forgetDeferred() { deferred_kind_ = TargetKind::None; }  // the state went stale
  void clearDeferredPause() { deferred_paused_ = false; }

  const TargetDecisionRecord& decision() const { return decision_; }
  const std::string& programName() const { return program_name_; }  // of the last program or excitation accepted
  int64_t accepted() const { return accepted_; }
  int64_t rejected() const { return rejected_; }
  int64_t lastRejectedId() const { return last_rejected_id_; }

 private:
  bool decode(TargetKind kind, const uint8_t* data, size_t size);
  // The decoded target's own check: sizes, finite values, codes; for a program, its moves; for an excitation, its
  // series.
  Refusal check(TargetKind kind, int64_t& detail, DropReason& reason);
  TargetDecision apply(TargetKind kind);
  int64_t utimeOf(TargetKind kind) const;
  bool isRepeat(int64_t id) const;
  bool supersededByStop() const;
  bool pausedAfter() const;
  bool defer(TargetKind kind, const uint8_t* data, size_t size, bool stale);
  Outcome decide(TargetKind kind, int64_t id, bool accepted, Refusal refusal, int64_t detail, const std::string& text);

  Channels channels_;
  MotionController& controller_;
  DropReporter& drops_;

  arm::pose_target_t pose_msg_;
  arm::joint_target_t joint_msg_;
  arm::program_t program_msg_;
  std::array<ProgramMove, kMaxProgramMoves> program_moves_{};
  int program_count_ = 0;
  arm::excitation_t excitation_msg_;
  FourierTrajectory excitation_;
  std::string program_unfit_;  // why the program or excitation just decoded cannot be run
  std::string program_name_;

  int64_t target_recv_utime_ = 0;  // when the target being taken in reached this host
  int64_t wake_stop_recv_utime_ = 0;
  struct PauseSeen {
    bool pause = false;  // a pause (else a resume, or nothing)
    int64_t recv_utime = 0;
  } wake_pause_;
  bool pause_due_ = false;

  TargetKind deferred_kind_ = TargetKind::None;
  std::vector<uint8_t> deferred_bytes_;
  int64_t deferred_utime_ = 0;
  bool deferred_paused_ = false;
  bool replay_paused_ = false;

  int64_t newest_target_utime_ = 0;
  int64_t accepted_ = 0;
  int64_t rejected_ = 0;
  int64_t last_rejected_id_ = 0;
  TargetDecisionRecord decision_;
};

}  // namespace arm
