#include "reflexes.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace arm {

const char* reflexName(Reflex reflex) {
  switch (reflex) {
    case Reflex::None: return "none";
    case Reflex::FollowingError: return "following_error";
    case Reflex::JointVelocity: return "joint_velocity";
    case Reflex::JointLimit: return "joint_limit";
    case Reflex::TorqueSaturation: return "torque_saturation";
    case Reflex::Oscillation: return "oscillation";
    case Reflex::LoopDelay: return "loop_delay";
    case Reflex::Collision: return "collision";
  }
  return "unknown";
}

namespace {

int64_t ticksOf(double time_s, double period_s, const char* key) {
  if (!(time_s >= 0.0) || !std::isfinite(time_s)) {
    throw std::invalid_argument(std::string("reflexes: expected ") + key + " >= 0 s, received " +
                                std::to_string(time_s));
  }
  return std::llround(time_s / period_s);
}

double sideOf(double value, double magnitude) { return std::copysign(magnitude, value); }

}  // namespace

bool ReflexSupervisor::Persistence::hold(int i, bool on, int64_t limit) noexcept {
  int64_t& held = ticks[static_cast<size_t>(i)];
  held = on ? held + 1 : 0;
  return held > limit;
}

ReflexSupervisor::ReflexSupervisor(const Config& config, const DynamicsModel* model)
    : config_(config),
      following_error_ticks_(0),
      torque_saturation_ticks_(0),
      precedence_ticks_(0),
      oscillation_(config.oscillation, config.period_s),
      loop_delay_(config.loop_delay) {
  if (!(config.period_s > 0.0)) {
    throw std::invalid_argument("reflexes: expected a period > 0 s, received " + std::to_string(config.period_s));
  }
  following_error_ticks_ = ticksOf(config.following_error_time_s, config.period_s, "following_error_time_s");
  torque_saturation_ticks_ = ticksOf(config.torque_saturation_time_s, config.period_s, "torque_saturation_time_s");
  precedence_ticks_ = ticksOf(config.collision_precedence_s, config.period_s, "collision_precedence_s");
  if (!(config.contact_threshold_Nm.array() <= config.collision_threshold_Nm.array()).all()) {
    throw std::invalid_argument("reflexes: expected each contact threshold at or below its collision threshold");
  }
  if (model != nullptr) {
    // One tick of the supervisor is one of the observer: its period is the supervisor's, whatever the config says.
    MomentumObserverConfig observer = config.observer;
    observer.period_s = config.period_s;
    observer_.emplace(*model, observer);
  }
}

void ReflexSupervisor::reset() noexcept {
  result_ = ReflexResult{};
  ticks_since_trip_ = 0;
  following_error_ = {};
  torque_saturation_ = {};
  oscillation_.reset();
  loop_delay_.reset();
  has_state_ = false;
  was_actuated_ = false;
}

void ReflexSupervisor::trip(Reflex reflex, int joint_index, double value, double threshold) noexcept {
  if (result_.tripped()) return;
  result_.reflex = reflex;
  result_.joint = joint_index + 1;
  result_.value = value;
  result_.threshold = threshold;
}

const ReflexResult& ReflexSupervisor::update(const ReflexInput& input) noexcept {
  // No loop is closed while the commands are not applied (brakes, drives disarmed): its delay means nothing then,
  // and the window starts afresh when they are again.
  bool loop_delay_trips = false;
  if (input.actuated) {
    loop_delay_trips = loop_delay_.update(input.state_seq, input.loop_delay_ticks);
  } else {
    loop_delay_.reset();
  }
  observe(input);
  check(input);
  if (loop_delay_trips) trip(Reflex::LoopDelay, -1, loop_delay_.lateOrLost(), config_.loop_delay.late_or_lost_limit);
  if (input.peer_hold && !result_.tripped()) {
    trip(Reflex::LoopDelay, -1, 0.0, 0.0);  // the count is the plant's or bridge's, in its status
    result_.by_peer = true;
  }
  if (result_.tripped()) ++ticks_since_trip_;
  checkCollision();
  has_state_ = true;
  was_actuated_ = input.actuated;
  return result_;
}

void ReflexSupervisor::checkCollision() noexcept {
  const bool supersedes = result_.tripped() && result_.reflex != Reflex::Collision && ticks_since_trip_ <= precedence_ticks_;
  if (result_.tripped() && !supersedes) return;
  for (int i = 0; i < kNumJoints; ++i) {
    const double r = result_.external_torque_Nm[i];
    const double limit = config_.collision_threshold_Nm[i];
    if (std::abs(r) <= limit) continue;
    if (supersedes) {
      result_.preceded_by = result_.reflex;
      result_.preceded_by_joint = result_.joint;
      result_.reflex = Reflex::None;  // so that trip() takes the collision
    }
    trip(Reflex::Collision, i, r, sideOf(r, limit));
    return;
  }
}

void ReflexSupervisor::observe(const ReflexInput& input) noexcept {
  if (!observer_) return;
  if (!has_state_) {
    observer_->reset(input.position_rad, input.velocity_rad_s);
  } else if (!loop_delay_.continuous() || !input.actuated || !was_actuated_) {
    // One tick's prediction cannot span a gap, nor a tick whose torque was not the applied one.
    observer_->reanchor(input.position_rad, input.velocity_rad_s);
  } else {
    observer_->update(input.position_rad, input.velocity_rad_s, input.applied_torque_Nm);
  }
  result_.external_torque_Nm = observer_->externalTorque();
  result_.contact = (result_.external_torque_Nm.cwiseAbs().array() > config_.contact_threshold_Nm.array()).any();
}

void ReflexSupervisor::check(const ReflexInput& in) noexcept {
  const JointVector error = in.position_rad - in.reference_position_rad;
  for (int i = 0; i < kNumJoints; ++i) {
    const double limit = config_.following_error_limit_rad[i];
    const bool beyond = in.has_reference && in.actuated && std::abs(error[i]) > limit;
    if (following_error_.hold(i, beyond, following_error_ticks_)) trip(Reflex::FollowingError, i, error[i], sideOf(error[i], limit));
  }
  // The rest watch the loop this controller closes: not an arm whose commands are not applied (it falls, or is moved
  // by hand, while the drives are disarmed); its first actuated state is checked.
  if (!in.actuated) return;
  for (int i = 0; i < kNumJoints; ++i) {
    const double w = in.velocity_rad_s[i];
    const double limit = config_.limits.velocity_max_rad_s[i];
    if (std::abs(w) > limit) trip(Reflex::JointVelocity, i, w, sideOf(w, limit));
  }
  for (int i = 0; i < kNumJoints; ++i) {
    const double q = in.position_rad[i];
    const double above = config_.limits.max_rad[i] + config_.joint_limit_margin_rad[i];
    const double below = config_.limits.min_rad[i] - config_.joint_limit_margin_rad[i];
    if (q > above) trip(Reflex::JointLimit, i, q, above);
    if (q < below) trip(Reflex::JointLimit, i, q, below);
  }
  for (int i = 0; i < kNumJoints; ++i) {
    const double tau = in.applied_torque_Nm[i];
    const double at = config_.torque_saturation_fraction * in.torque_limit_Nm[i];
    if (torque_saturation_.hold(i, in.actuated && std::abs(tau) >= at, torque_saturation_ticks_)) trip(Reflex::TorqueSaturation, i, tau, sideOf(tau, at));
  }
  const JointVector velocity_error =
      in.has_reference ? JointVector(in.velocity_rad_s - in.reference_velocity_rad_s) : in.velocity_rad_s;
  const int oscillating = oscillation_.update(velocity_error);
  if (oscillating >= 0) trip(Reflex::Oscillation, oscillating, oscillation_.amplitude(oscillating), config_.oscillation.floor_rad_s);
}

}  // namespace arm
