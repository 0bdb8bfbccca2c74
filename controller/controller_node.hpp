#pragma once
// arm-controller's wiring: every ARM_STATE of a wake-up is checked and the newest good one gets one ARM_COMMAND;
// targets go to the TargetIntake, motion commands to MotionCommands, and ControllerStatus publishes
// ARM_CONTROLLER_STATUS at a fixed rate and at once on a change of mode or a reflex. A tick reads top to bottom: wake
// (the freshness check, a status that is due), take the messages in, answer the newest state (the reflexes see it
// first; while one is latched its reaction answers instead of the main law), publish what changed.
#include <arm/joint_command_t.hpp>
#include <arm/joint_state_t.hpp>

#include "arm_config/config.hpp"
#include "arm_lcm/channels.hpp"
#include "arm_lcm/drop_reporter.hpp"
#include "arm_lcm/lcm_bus.hpp"
#include "arm_loop/clock.hpp"
#include "arm_loop/deadline.hpp"
#include "arm_loop/latency_histogram.hpp"
#include "arm_loop/loop_clock.hpp"
#include "controller_status.hpp"
#include "motion_commands.hpp"
#include "motion_controller.hpp"
#include "reflex_guard.hpp"
#include "target_intake.hpp"

namespace arm {

class ControllerNode {
 public:
  ControllerNode(const SystemConfig& config, LcmBus& bus, const ClockSource& clock);

  // Runs until SIGINT or SIGTERM arrives on stop_fd. Returns the exit status.
  int run(int stop_fd);

  // The loop's steps, public so that tests drive them with their own clock.
  // Takes in the states and targets waiting, as of now_ns, and answers the newest state. Returns how many.
  int handleLcm(int64_t now_ns, int max_messages = 256);
  // handleLcm()'s second half: the newest state's command and the statuses the wake-up calls for; nothing when
  // nothing waits for an answer. On a bus shared with another node, whose own handleLcm() may take this node's
  // messages in, the caller answers them before that node goes on (arm-sim's lockstep on one memq:// bus). What it
  // throws is caught and counted as a handler's failure (LcmBus::handlerFailures).
  void answerWakeUp();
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
  void onState(const uint8_t* data, size_t size);
  void onTarget(TargetKind kind, const uint8_t* data, size_t size, int64_t recv_utime);
  void onMotion(const uint8_t* data, size_t size, int64_t recv_utime);
  void answerTarget(TargetIntake::Outcome outcome);
  void answerNewestState();  // the newest good state taken in by this wake-up gets its one command
  // A reflex tripped on this state, or its stop escalated (ReflexGuard::tick): the status and the log say so.
  void onReflex();
  Reflex latchedReflex() const { return reflexes_.latched() ? reflexes_.result().reflex : Reflex::None; }
  // Sent once the status is `late_ns` past due.
  void publishStatusIfDue(int64_t now_ns, int64_t late_ns);

  SystemConfig config_;
  Channels channels_;
  LcmBus& bus_;
  LoopClock clock_;
  int64_t lcm_now_ns_ = 0;  // the loop's time while handleLcm() runs the handlers
  MotionController controller_;
  ReflexGuard reflexes_;
  DropReporter drops_;
  TargetIntake intake_;
  MotionCommands motion_;
  ControllerCounters counters_;
  LatencyHistogram handler_latency_;  // state taken in by LCM -> command published
  ControllerStatus status_;
  Publisher<arm::joint_command_t> command_publisher_;
  int64_t status_period_ns_ = 0;  // 0 until startStatusSchedule(): steps driven from outside publish statuses themselves
  int64_t next_status_ns_ = 0;

  // Messages kept from tick to tick so decoding does not allocate.
  arm::joint_state_t state_msg_;       // the newest good state
  arm::joint_state_t incoming_state_;  // where each arriving state is decoded and checked
  bool state_pending_ = false;         // a good state came in this wake-up
  bool state_is_new_ = false;          // ...with a new seq (not only the same sample again)
  arm::joint_command_t command_msg_;
  int64_t command_seq_ = 0;
  std::array<char, 320> reflex_text_{};  // the reflex's log line, made without allocating

  StreamOrder state_order_;
  Deadline state_deadline_{msToNs(config_.controller.state_timeout_ms)};  // armed at the last valid state
  bool state_stale_ = false;
  int64_t stale_since_ns_ = 0;
};

}  // namespace arm
