#pragma once
// The bridge's own reflex: when the commands it applies answer states older than the controller was made for
// (the delay its loops are proven stable with, at least controller.worst_case_delay_ticks), for more than the loop_delay reflex's limit of its window, the host's loop
// cannot be trusted, and every drive is put into its own position hold at where the arm is: ODrive position control,
// MIT stiffness and damping, with the model's gravity there as the feed-forward. The drives close that hold at their
// own rate, however late the controller is, and the arm does not sag under gravity (the bridge still feeds their
// watchdogs). It lets go once a whole window of states
// has been answered on time again; the controller, told by the state's reflex_hold, has latched its own loop_delay by
// then and holds too, until the operator recovers. Nothing here allocates or throws after construction.
#include <memory>

#include "arm_config/config.hpp"
#include "arm_math/actuator_command.hpp"
#include "arm_math/dynamics_model.hpp"
#include "arm_safety/loop_watch.hpp"

namespace arm {

class OwnHold {
 public:
  explicit OwnHold(const SystemConfig& config);

  enum class Change { None, Started, Released };
  // A state published at the measured q, while the commands in force answer state `answered_seq` (-1: no command of
  // the controller's applies, which starts the window afresh and never lets go).
  Change onState(int64_t state_seq, int64_t answered_seq, const JointVector& q) noexcept;
  // Disarmed, faulted, or arming again: the drives are not held by this any more, and the window starts afresh.
  void reset() noexcept;

  bool holding() const noexcept { return watch_.holding(); }
  const ActuatorCommand& command() const noexcept { return hold_; }  // while holding: what every drive is sent
  const LoopWatch& watch() const noexcept { return watch_; }

 private:
  LoopWatch watch_;
  std::unique_ptr<DynamicsModel> model_;
  DriveHoldGains gains_;
  ActuatorCommand hold_;
};

}  // namespace arm
