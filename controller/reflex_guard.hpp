#pragma once
// The controller's reflexes around its main law, per state: the supervision (reflexes.hpp) with its inputs made from
// the state stream (the loop delay from the commands' and states' seqs, the torque that acted over the tick), the
// reaction it calls for (reflex_reaction.hpp), and the operator's recovery. Once a reflex trips it stays latched
// until recover() succeeds, which it does only once the cause is gone: the arm at rest, and no contact.
// observe() allocates nothing and throws nothing.
#include <cstddef>
#include <cstdint>
#include <memory>

#include "arm_math/dynamics_model.hpp"
#include "arm_math/motion_settings.hpp"
#include "loop_delay_meter.hpp"
#include "motion_controller.hpp"
#include "reflex_settings.hpp"

namespace arm {

// One state as the guard needs it.
struct ObservedState {
  JointVector position_rad = JointVector::Zero();
  JointVector velocity_rad_s = JointVector::Zero();
  // The torque field: what the actuators gave up to this sample (a sensor's reading, the plant's measuredTorque()).
  JointVector torque_Nm = JointVector::Zero();
  int64_t seq = 0;
  int64_t command_seq = -1;  // the newest command the plant or bridge took; -1: none (not actuated)
  bool reflex_hold = false;  // the plant or bridge holds the arm on its own reflex
  int64_t utime = 0;
};

enum class Recovery { Recovered, NothingToRecover, StillMoving, StillInContact, StillHeld };

class ReflexGuard {
 public:
  // `tolerated_delay_ticks`: the largest loop delay the main law is proven stable with (at least the configured
  // worst case); states later than that count as late. Throws std::invalid_argument for settings out of range.
  ReflexGuard(const ReflexSettings& settings, const MotionControllerConfig& controller, int tolerated_delay_ticks);

  enum class Event {
    None,
    Tripped,    // a reflex tripped on this state, and its reaction started
    Escalated,  // a category-2 stop did not come to rest in time: the fallback hold took over
    Superseded, // a collision was found to cause the reflex that tripped just before: its reaction takes over
  };
  // A new state, before the main law's tick for it; `controller` is as the last tick left it (its reference is the
  // one this state answers). The caller makes the motion controller give up its move on either event.
  Event observe(const ObservedState& state, const MotionController& controller) noexcept;
  // The controller's whole tick for a state under its reflexes, as arm-controller runs it and the in-process tests
  // close it over the simulated arm: observe() when the state is new, the motion controller gives up its move on an
  // event (a category-2 stop brakes along the path first), then its own prepare() and update(); while a reaction
  // answers, the main law tracks the arm as if not followed, so that it takes over again without a jump. The
  // command to send is then command(controller).
  Event tick(MotionController& controller, const ObservedState& state, bool is_new, double t_s) noexcept;
  const ActuatorCommand& command(const MotionController& controller) const noexcept {
    return overridesLaw() ? command() : controller.command();
  }
  // The command answering state `state_seq` went out with seq `command_seq`.
  void sent(int64_t command_seq, int64_t state_seq) noexcept { meter_.sent(command_seq, state_seq); }

  bool latched() const noexcept { return supervisor_.tripped(); }
  const ReflexResult& result() const noexcept { return supervisor_.result(); }
  int64_t tripUtime() const noexcept { return trip_utime_; }  // the state's utime it tripped on; 0 if none
  const ReflexReaction& reaction() const noexcept { return reaction_; }
  // The reaction replaces the main law: command() is what the actuators get.
  bool overridesLaw() const noexcept { return reaction_.overridesLaw(); }
  const ActuatorCommand& command() const noexcept { return reaction_.command(); }

  // The operator's recovery: refused until every joint has been slower than the reaction's rest velocity for its rest
  // time, while a contact is flagged (recoveryValue() is then the fastest |w| of the last state, or the largest
  // |external torque|), and while the plant or bridge still holds the arm on its own reflex.
  Recovery recover() noexcept;
  double recoveryValue() const noexcept { return recovery_value_; }
  const ReflexSettings& settings() const noexcept { return settings_; }
  int toleratedDelayTicks() const noexcept { return tolerated_delay_ticks_; }

 private:
  ReflexSettings settings_;
  int tolerated_delay_ticks_;
  std::unique_ptr<DynamicsModel> model_;
  ReflexSupervisor supervisor_;
  ReflexReaction reaction_;
  LoopDelayMeter meter_;
  JointVector torque_limit_Nm_;
  JointVector last_velocity_rad_s_ = JointVector::Zero();
  int64_t rest_ticks_ = 0;        // states in a row with every joint slower than the rest velocity
  int64_t rest_limit_ticks_ = 0;  // rest_time_s in states
  int64_t trip_utime_ = 0;
  double recovery_value_ = 0.0;
  bool peer_hold_ = false;  // the last state's reflex_hold
};

// The latched reflex in words, for the status and the log, into `out` (no allocation): what tripped, on which joint,
// its value against its threshold, and the reaction. Returns the length written (cut at capacity).
size_t describeReflex(const ReflexGuard& guard, char* out, size_t capacity) noexcept;
// The reflex's unit: "rad", "rad/s", "N m", or "states" (loop_delay: late or lost states in its window).
const char* reflexUnit(Reflex reflex) noexcept;

}  // namespace arm
