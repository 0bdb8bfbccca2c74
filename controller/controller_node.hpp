#pragma once
// arm-controller's I/O: answers every ARM_STATE with one ARM_COMMAND from inside the LCM handler,
// takes targets, and publishes ARM_CONTROLLER_STATUS at a fixed rate and at once on a change of mode.
#include <arm/controller_status_t.hpp>
#include <arm/joint_command_t.hpp>
#include <arm/joint_state_t.hpp>
#include <arm/joint_target_t.hpp>
#include <arm/motion_command_t.hpp>
#include <arm/pose_target_t.hpp>
#include <arm/program_t.hpp>

#include "arm_runtime/channels.hpp"
#include "arm_runtime/config.hpp"
#include "arm_runtime/lcm_bus.hpp"
#include "arm_runtime/drop_reporter.hpp"
#include "arm_runtime/latency_histogram.hpp"
#include "arm_runtime/loop_clock.hpp"
#include "motion_controller.hpp"

namespace arm {

class ControllerNode {
 public:
  ControllerNode(const SystemConfig& config, LcmBus& bus, const ClockSource& clock);

  // Runs until SIGINT or SIGTERM arrives on stop_fd. Returns the exit status.
  int run(int stop_fd);

  // The loop's steps, public so that tests drive them with their own clock.
  int handleLcm(int64_t now_ns, int max_messages = 256);  // the states and targets waiting, as of now_ns; how many
  // Faults when ARM_STATE has been silent past controller.state_timeout_ms. Returns the ms until it would.
  int checkStateFresh(int64_t now_ns);
  void publishStatus(int64_t now_ns);
  // run()'s status schedule, from now_ns: a status every controller.status_rate_hz period, sent after a command
  // once due (answerNewestState), or by onWake() a loop period later when no state comes.
  void startStatusSchedule(int64_t now_ns);
  // What each wake-up of run()'s loop does first: the freshness check and a status that is due. Returns how
  // long the loop may wait at most, in ms.
  int onWake(int64_t now_ns);
  const DropCounters& drops() const { return drops_.counters(); }

 private:
  void answerNewestState();  // the newest good state taken in by this wake-up gets its one command
  void onState(const uint8_t* data, size_t size);
  void onPoseTarget(const uint8_t* data, size_t size);
  void onJointTarget(const uint8_t* data, size_t size);
  void onMotion(const uint8_t* data, size_t size, int64_t recv_utime);
  void onProgram(const uint8_t* data, size_t size);
  // Carries out a checked motion command; the reply, and whether it was refused.
  std::string applyMotion(const arm::motion_command_t& command, bool& refused);
  void noteMotionProgress();  // a stop or pause that has come to rest says so in the message
  void decide(const TargetDecision& decision, int64_t id, const char* what);
  bool isRepeat(int64_t id) const;
  // Of the target or program being taken in: it arrived before a stop of the same wake-up; a pause came after it.
  bool supersededByStop() const;
  void pauseIfPausedAfter(const TargetDecision& decision);
  int64_t target_recv_utime_ = 0;  // when the target or program being taken in reached this host
  // This wake-up's stop, and its last pause or resume, with when each reached this host (0: none).
  int64_t wake_stop_recv_utime_ = 0;
  struct PauseSeen {
    bool pause = false;  // a pause (else a resume, or nothing)
    int64_t recv_utime = 0;
  } wake_pause_;
  // Why a target may not be used (its check, its order, a fault); nothing when it may.
  std::optional<std::string> refusal(std::optional<DropReason> reason, int64_t utime, const char* what);
  int64_t newest_target_utime_ = 0;
  ControllerMode displayedMode(int64_t now_ns) const;
  void publishStatusIfModeChanged();
  // Sent once the status is `late_ns` past due.
  void publishStatusIfDue(int64_t now_ns, int64_t late_ns);
  int64_t status_period_ns_ = 0;  // 0 until startStatusSchedule(): steps driven from outside publish statuses themselves
  int64_t next_status_ns_ = 0;

  SystemConfig config_;
  Channels channels_;
  LcmBus& bus_;
  LoopClock clock_;
  int64_t lcm_now_ns_ = 0;  // the loop's time while handleLcm() runs the handlers
  MotionController controller_;
  Publisher<arm::joint_command_t> command_publisher_;
  Publisher<arm::controller_status_t> status_publisher_;

  // Messages kept from tick to tick so decoding does not allocate.
  arm::joint_state_t state_msg_;       // the newest good state
  arm::joint_state_t incoming_state_;  // where each arriving state is decoded and checked
  bool state_pending_ = false;         // a good state came in this wake-up
  bool state_is_new_ = false;          // ...with a new seq (not only the same sample again)
  int64_t state_recv_utime_ = 0;
  arm::joint_command_t command_msg_;
  arm::pose_target_t pose_target_msg_;
  arm::joint_target_t joint_target_msg_;
  arm::motion_command_t motion_msg_;
  arm::program_t program_msg_;
  std::array<ProgramMove, kMaxProgramMoves> program_moves_{};
  std::string program_name_;  // of the program running
  arm::controller_status_t status_msg_;

  // A target that came before the first state waits for it (latest wins), instead of being refused.
  enum class PendingTarget { None, Pose, Joint, Program };
  PendingTarget pending_ = PendingTarget::None;
  std::vector<uint8_t> pending_bytes_;
  int64_t pending_utime_ = 0;
  bool deferUntilFirstState(PendingTarget kind, const uint8_t* data, size_t size);
  void replayPendingTarget();

  int64_t last_state_seq_ = -1;
  StreamOrder state_order_;
  int64_t last_state_ns_ = -1;  // when the last valid state came; -1 before the first
  bool state_stale_ = false;
  int64_t states_lost_ = 0;
  int64_t state_timeouts_ = 0;
  int64_t stale_since_ns_ = 0;
  int64_t command_seq_ = 0;
  int64_t states_received_ = 0;
  int64_t commands_sent_ = 0;
  int64_t targets_accepted_ = 0;
  int64_t targets_rejected_ = 0;
  DropReporter drops_;

  // The last motion command taken, acknowledged in the status by its utime.
  int64_t newest_motion_utime_ = 0;
  int64_t motion_utime_ = 0;
  int8_t motion_action_ = 0;
  bool motion_refused_ = false;
  std::string motion_reply_;
  bool motion_ack_due_ = false;  // a motion command was taken in: the status answers it at the end of the wake-up
  bool pause_pending_ = false;   // a pause for the target waiting for the first state
  RateLimiter motion_log_{1'000'000'000};
  int64_t target_drops_seen_ = 0;
  MotionState last_motion_state_ = MotionState::Running;
  MotionState last_published_motion_state_ = MotionState::Running;

  int64_t last_rejected_id_ = 0;
  int64_t last_rejection_ns_ = 0;
  bool showing_rejection_ = false;  // mode reads "rejected" for rejected_display_s, unless a target is accepted
  std::string last_rejection_;
  std::string message_;
  ControllerMode last_published_mode_ = ControllerMode::Idle;
  bool status_published_ = false;
  LatencyHistogram handler_latency_;  // state taken in by LCM -> command published
};

}  // namespace arm
