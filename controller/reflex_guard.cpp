#include "reflex_guard.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace arm {
namespace {

ReflexSupervisor::Config supervisionOf(const ReflexSettings& settings, const MotionControllerConfig& controller,
                                       int tolerated_delay_ticks) {
  ReflexSupervisor::Config config = settings.supervision;
  config.period_s = controller.period_s;
  config.limits = controller.limits;
  config.loop_delay.worst_case_delay_ticks = tolerated_delay_ticks;
  return config;
}

}  // namespace

ReflexGuard::ReflexGuard(const ReflexSettings& settings, const MotionControllerConfig& controller,
                         int tolerated_delay_ticks)
    : settings_(settings),
      tolerated_delay_ticks_(tolerated_delay_ticks),
      model_(makeDynamicsModel(controller.dynamics)),
      supervisor_(supervisionOf(settings, controller, tolerated_delay_ticks), model_.get()),
      reaction_(settings.reaction, *model_, controller.geometry, controller.period_s),
      torque_limit_Nm_(controller.motion.joint_control.velocity.torque_max_Nm),
      rest_limit_ticks_(std::llround(settings.reaction.rest_time_s / controller.period_s)) {}

ReflexGuard::Event ReflexGuard::observe(const ObservedState& state, const MotionController& controller) noexcept {
  const bool was_latched = supervisor_.tripped();
  const Reflex was = supervisor_.result().reflex;
  const ControllerMode mode = controller.mode();
  ReflexInput in;
  in.position_rad = state.position_rad;
  in.velocity_rad_s = state.velocity_rad_s;
  // Only the main law follows a reference: a reaction's own is not supervised against it.
  in.has_reference = !was_latched && controller.hasState() &&
                     (mode == ControllerMode::Moving || mode == ControllerMode::Holding);
  in.reference_position_rad = controller.qRef();
  in.reference_velocity_rad_s = controller.reference().velocity_rad_s;
  in.applied_torque_Nm = state.torque_Nm;  // what acted up to this sample: the tick's torque
  in.torque_limit_Nm = torque_limit_Nm_;
  in.state_seq = state.seq;
  in.actuated = state.command_seq >= 0;
  in.loop_delay_ticks = meter_.delayTicks(state.seq, state.command_seq);
  in.peer_hold = state.reflex_hold;
  peer_hold_ = state.reflex_hold;
  supervisor_.update(in);
  last_velocity_rad_s_ = state.velocity_rad_s;
  rest_ticks_ = state.velocity_rad_s.cwiseAbs().maxCoeff() < settings_.reaction.rest_velocity_rad_s ? rest_ticks_ + 1 : 0;

  const Reflex now = supervisor_.result().reflex;
  if (now != was) {  // tripped, or a collision found to be the cause of the reflex before
    trip_utime_ = state.utime;
    reaction_.start(reactionFor(now, settings_.reaction.collision), state.position_rad, state.velocity_rad_s);
    return was_latched ? Event::Superseded : Event::Tripped;
  }
  if (reaction_.reaction() == Reaction::None) {
    reaction_.record(state.position_rad);
    return Event::None;
  }
  const bool was_escalated = reaction_.escalated();
  reaction_.update(state.position_rad, state.velocity_rad_s);
  return reaction_.escalated() && !was_escalated ? Event::Escalated : Event::None;
}

ReflexGuard::Event ReflexGuard::tick(MotionController& controller, const ObservedState& state, bool is_new,
                                     double t_s) noexcept {
  const Event event = is_new ? observe(state, controller) : Event::None;
  if (event == Event::Tripped && reaction_.reaction() == Reaction::Stop) {
    controller.stop();  // category 2: the main law brakes along the path, then holds
  } else if (event != Event::None) {
    controller.abandon();
  }
  const bool followed = state.command_seq >= 0;
  controller.prepare(state.position_rad, followed);  // a move to start again from here is planned before the tick
  controller.update(state.position_rad, state.velocity_rad_s, state.torque_Nm, followed && !overridesLaw(), t_s);
  return event;
}

Recovery ReflexGuard::recover() noexcept {
  if (!supervisor_.tripped()) return Recovery::NothingToRecover;
  const double fastest = last_velocity_rad_s_.cwiseAbs().maxCoeff();
  if (rest_ticks_ <= rest_limit_ticks_) {
    recovery_value_ = fastest;
    return Recovery::StillMoving;
  }
  if (supervisor_.result().contact) {
    recovery_value_ = supervisor_.result().external_torque_Nm.cwiseAbs().maxCoeff();
    return Recovery::StillInContact;
  }
  if (peer_hold_) return Recovery::StillHeld;
  supervisor_.reset();
  reaction_.clear();
  trip_utime_ = 0;
  recovery_value_ = 0.0;
  return Recovery::Recovered;
}

const char* reflexUnit(Reflex reflex) noexcept {
  switch (reflex) {
    case Reflex::FollowingError:
    case Reflex::JointLimit: return "rad";
    case Reflex::JointVelocity:
    case Reflex::Oscillation: return "rad/s";
    case Reflex::TorqueSaturation:
    case Reflex::Collision: return "N m";
    case Reflex::LoopDelay: return "states";
    case Reflex::None: break;
  }
  return "";
}

size_t describeReflex(const ReflexGuard& guard, char* out, size_t capacity) noexcept {
  const ReflexResult& r = guard.result();
  if (!r.tripped() || capacity == 0) return 0;
  const char* unit = reflexUnit(r.reflex);
  const char* reaction = reactionName(guard.reaction().reaction());
  const char* escalated = guard.reaction().escalated() ? " (the stop did not come to rest)" : "";
  char preceded[64] = "";
  if (r.preceded_by != Reflex::None) {
    fmt::format_to_n(preceded, sizeof preceded - 1, ", after {} on joint {}", reflexName(r.preceded_by),
                     r.preceded_by_joint);
  }
  fmt::format_to_n_result<char*> written{out, 0};
  if (r.reflex == Reflex::LoopDelay && r.by_peer) {
    written = fmt::format_to_n(out, capacity,
                               "reflex loop_delay: the plant or bridge holds the arm, its commands too late (its "
                               "status says more); reaction {}: no target until armctl recover",
                               reaction);
  } else if (r.reflex == Reflex::LoopDelay) {
    written = fmt::format_to_n(out, capacity,
                               "reflex loop_delay: {:.0f} of the last {} states late or lost (limit {:.0f}, beyond "
                               "{} ticks of delay); reaction {}{}: no target until armctl recover",
                               r.value, guard.settings().supervision.loop_delay.window_ticks, r.threshold,
                               guard.toleratedDelayTicks(), reaction, escalated);
  } else {
    written = fmt::format_to_n(out, capacity,
                               "reflex {} on joint {}: {:.4g} {} beyond {:.4g} {}{}; reaction {}{}: no target until "
                               "armctl recover",
                               reflexName(r.reflex), r.joint, r.value, unit, r.threshold, unit, preceded, reaction,
                               escalated);
  }
  return std::min(written.size, capacity);
}

}  // namespace arm
