#include "reflex_reaction.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace arm {

const char* reactionName(Reaction reaction) {
  switch (reaction) {
    case Reaction::None: return "none";
    case Reaction::Stop: return "stop";
    case Reaction::Hold: return "hold";
    case Reaction::Float: return "float";
    case Reaction::Retract: return "retract";
  }
  return "unknown";
}

Reaction reactionFor(Reflex reflex, CollisionReaction collision) {
  switch (reflex) {
    case Reflex::None: return Reaction::None;
    // The main law still works: it can stop the arm along its path.
    case Reflex::FollowingError:
    case Reflex::TorqueSaturation: return Reaction::Stop;
    // Pushing on would hold the force: the contact must be left.
    case Reflex::Collision: return collision == CollisionReaction::Retract ? Reaction::Retract : Reaction::Float;
    // The main law is what failed, or the arm is past where its path may go.
    case Reflex::JointVelocity:
    case Reflex::JointLimit:
    case Reflex::Oscillation:
    case Reflex::LoopDelay: return Reaction::Hold;
  }
  return Reaction::Hold;
}

namespace {

int64_t positiveTicksOf(double time_s, double period_s, const char* key) {
  if (!(time_s > 0.0) || !std::isfinite(time_s)) {
    throw std::invalid_argument(std::string("reflex reaction: expected ") + key + " > 0 s, received " +
                                std::to_string(time_s));
  }
  return std::llround(time_s / period_s);
}

void requirePositiveGain(double value, const char* key) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument(std::string("reflex reaction: expected ") + key + " > 0, received " +
                                std::to_string(value));
  }
}

}  // namespace

ReflexReaction::ReflexReaction(const ReactionConfig& config, const DynamicsModel& model, const ArmGeometry& geometry,
                               double period_s)
    : config_(config),
      model_(&model),
      geometry_(geometry),
      period_s_(period_s),
      rest_limit_ticks_(positiveTicksOf(config.rest_time_s, period_s, "rest_time_s")),
      stop_limit_ticks_(positiveTicksOf(config.stop_timeout_s, period_s, "stop_timeout_s")),
      retract_ticks_(positiveTicksOf(config.retract_time_s, period_s, "retract_time_s")) {
  requirePositiveGain(config.damping_per_s, "damping_per_s");
  requirePositiveGain(config.hold_frequency_rad_s, "hold_frequency_rad_s");
  requirePositiveGain(config.rest_velocity_rad_s, "rest_velocity_rad_s");
  requirePositiveGain(config.retract_m, "retract_m");
}

void ReflexReaction::record(const JointVector& q) noexcept {
  track_[static_cast<size_t>(track_head_)] = q;
  track_head_ = (track_head_ + 1) % kTrackCapacity;
  if (track_size_ < kTrackCapacity) ++track_size_;
}

JointVector ReflexReaction::wayBack(const JointVector& q) const noexcept {
  const Pose2d here = forwardKinematics(geometry_, q);
  JointVector back = q;
  for (int age = 1; age <= track_size_; ++age) {
    back = track_[static_cast<size_t>((track_head_ - age + kTrackCapacity) % kTrackCapacity)];
    const Pose2d there = forwardKinematics(geometry_, back);
    if (std::hypot(there.x - here.x, there.y - here.y) >= config_.retract_m) break;
  }
  return back;
}

void ReflexReaction::setGains(const JointVector& q, bool stiff) noexcept {
  inertia_ = setHoldGains(command_, *model_, q, holdGains(config_), stiff);
}

void ReflexReaction::start(Reaction reaction, const JointVector& q, const JointVector& w) noexcept {
  reaction_ = reaction;
  ticks_ = 0;
  rest_ticks_ = 0;
  holding_ = false;
  command_ = ActuatorCommand{};
  command_.position_ref_rad = q;
  setGains(q, reaction == Reaction::Retract);
  if (reaction == Reaction::Retract) {
    retract_from_ = q;
    retract_to_ = wayBack(q);
  }
  update(q, w);
  ticks_ = 0;
}

void ReflexReaction::update(const JointVector& q, const JointVector& w) noexcept {
  if (reaction_ == Reaction::None) return;
  ++ticks_;
  rest_ticks_ = w.cwiseAbs().maxCoeff() < config_.rest_velocity_rad_s ? rest_ticks_ + 1 : 0;
  switch (reaction_) {
    case Reaction::None: return;
    case Reaction::Stop:
      if (ticks_ > stop_limit_ticks_ && !atRest()) {
        escalated_ = true;
        start(Reaction::Hold, q, w);
      }
      return;
    case Reaction::Float:
      command_.position_ref_rad = q;  // no stiffness: only the damping acts
      command_.velocity_ref_rad_s.setZero();
      command_.torque_Nm = gravity(q) + model_->friction(w);
      return;
    case Reaction::Hold:
      if (!holding_ && atRest()) {
        holding_ = true;
        setGains(q, true);
        command_.position_ref_rad = q;  // where it came to rest
      }
      if (!holding_) command_.position_ref_rad = q;
      command_.velocity_ref_rad_s.setZero();
      command_.torque_Nm = gravity(q);
      return;
    case Reaction::Retract: {
      // A smooth step, 3 s^2 - 2 s^3, from where the contact was found to the way back, then held there.
      const double s = std::min(1.0, static_cast<double>(ticks_) / static_cast<double>(retract_ticks_));
      const double shape = s * s * (3.0 - 2.0 * s);
      const double rate = s < 1.0 ? 6.0 * s * (1.0 - s) / (static_cast<double>(retract_ticks_) * period_s_) : 0.0;
      command_.position_ref_rad = retract_from_ + shape * (retract_to_ - retract_from_);
      command_.velocity_ref_rad_s = rate * (retract_to_ - retract_from_);
      command_.torque_Nm = gravity(q);
      return;
    }
  }
}

void ReflexReaction::clear() noexcept {
  reaction_ = Reaction::None;
  escalated_ = false;
  holding_ = false;
  ticks_ = 0;
  rest_ticks_ = 0;
  command_ = ActuatorCommand{};
  track_size_ = 0;  // the way back starts from where the arm is now
}

}  // namespace arm
