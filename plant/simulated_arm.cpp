#include "simulated_arm.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "arm_math/angles.hpp"

namespace arm {

SimulatedArm::SimulatedArm(const SimulatedArmConfig& config)
    : model_(makeDynamicsModel(config.dynamics.withPayload(config.deviations.payload_kg))),
      obstacle_(config.obstacle, config.geometry),
      deviations_(config.deviations),
      period_ns_(std::llround(config.period_s * 1e9)),
      delay_ns_(std::llround(config.deviations.actuation_delay_us * 1e3)),
      torque_limit_Nm_(config.torque_limit_Nm),
      rng_(static_cast<uint64_t>(config.deviations.noise_seed)) {
  // One pending command per tick of delay, and one for the tick in progress. The config allows at most
  // kMaxActuationDelayTicks; this guards hand-built configs.
  static_assert(kQueueCapacity >= kMaxActuationDelayTicks + 2);
  if (delay_ns_ > static_cast<int64_t>(kQueueCapacity - 2) * period_ns_) {
    throw ConfigError("config key 'plant.actuation_delay_us': " + std::to_string(deviations_.actuation_delay_us) +
                      " us is more than " + std::to_string(kQueueCapacity - 2) + " ticks of the loop");
  }
  if (deviations_.encoder_counts_per_turn > 0) encoder_step_rad_ = kTwoPi / deviations_.encoder_counts_per_turn;
  truth_.position_rad = config.initial_position_rad;
  measure();
}

std::string SimulatedArm::describe() const {
  std::string text = std::string("model ") + model_->name();
  if (model_->substeps() > 1) text += " (" + std::to_string(model_->substeps()) + " RK4 substeps a tick)";
  const PlantDeviations& d = deviations_;
  char part[160];
  std::snprintf(part, sizeof part, ", payload %g kg, actuation delay %g us, encoder %s, noise %g rad / %g rad/s",
                d.payload_kg, d.actuation_delay_us,
                d.encoder_counts_per_turn > 0 ? (std::to_string(d.encoder_counts_per_turn) + " counts/turn").c_str()
                                              : "exact",
                d.position_noise_rad, d.velocity_noise_rad_s);
  return text + part;
}

void SimulatedArm::command(const ActuatorCommand& command, int64_t answered_tick) {
  const int64_t effective = std::max(answered_tick * period_ns_ + delay_ns_, tick_ * period_ns_);
  if (queue_size_ == kQueueCapacity) {  // cannot happen within the checked delay; keep the newest anyway
    active_ = queue_[queue_head_].command;
    queue_head_ = (queue_head_ + 1) % kQueueCapacity;
    --queue_size_;
  }
  // Commands come in order, so effective times never decrease; a repeat for the same time replaces it.
  if (queue_size_ > 0) {
    Pending& last = queue_[(queue_head_ + queue_size_ - 1) % kQueueCapacity];
    if (last.effective_ns >= effective) {
      last.command = command;
      return;
    }
  }
  queue_[(queue_head_ + queue_size_) % kQueueCapacity] = {effective, command};
  ++queue_size_;
  promoteUpTo(tick_ * period_ns_);
}

void SimulatedArm::release() {
  queue_size_ = 0;
  active_ = ActuatorCommand{};
  measured_torque_.setZero();
}

void SimulatedArm::promoteUpTo(int64_t now_ns) {
  while (queue_size_ > 0 && queue_[queue_head_].effective_ns <= now_ns) {
    active_ = queue_[queue_head_].command;
    queue_head_ = (queue_head_ + 1) % kQueueCapacity;
    --queue_size_;
  }
}

JointVector SimulatedArm::effort(const ActuatorCommand& command, const JointState& state) const {
  if (!command.hasImpedance()) return command.torque_Nm;  // guarded already: exact, no arithmetic
  const JointVector tau = command.effortAt(state.position_rad, state.velocity_rad_s);
  return tau.cwiseMax(-torque_limit_Nm_).cwiseMin(torque_limit_Nm_);
}

JointVector SimulatedArm::torqueOver(int64_t from_ns, int64_t to_ns) {
  promoteUpTo(from_ns);
  if (queue_size_ == 0 || queue_[queue_head_].effective_ns >= to_ns) return effort(active_, truth_);
  JointVector sum = JointVector::Zero();
  int64_t t = from_ns;
  while (queue_size_ > 0 && queue_[queue_head_].effective_ns < to_ns) {
    const Pending& next = queue_[queue_head_];
    sum += effort(active_, truth_) * static_cast<double>(next.effective_ns - t);
    t = next.effective_ns;
    active_ = next.command;
    queue_head_ = (queue_head_ + 1) % kQueueCapacity;
    --queue_size_;
  }
  sum += effort(active_, truth_) * static_cast<double>(to_ns - t);
  return sum / static_cast<double>(to_ns - from_ns);
}

JointVector SimulatedArm::withPush(const JointVector& actuators_Nm) const {
  // The obstacle pushes with what it does at the start of each substep, as the actuators' torque is taken.
  if (!obstacle_.enabled()) return actuators_Nm;  // without one the arm stays its model bit for bit
  return actuators_Nm + obstacle_.contact(truth_.position_rad, truth_.velocity_rad_s).torque_Nm;
}

void SimulatedArm::step() {
  const int substeps = model_->substeps();
  const int64_t start = tick_ * period_ns_;
  // The actuators' torque over the tick, as the model integrated it: what a torque sensor averages over the tick.
  JointVector over_tick = JointVector::Zero();
  if (substeps == 1) {
    over_tick = torqueOver(start, start + period_ns_);
    model_->step(truth_, withPush(over_tick));
  } else {
    for (int j = 0; j < substeps; ++j) {
      const int64_t from = start + period_ns_ * j / substeps;
      const int64_t to = start + period_ns_ * (j + 1) / substeps;
      const JointVector tau = torqueOver(from, to);
      over_tick += tau * (static_cast<double>(to - from) / static_cast<double>(period_ns_));
      model_->substep(truth_, withPush(tau));
    }
  }
  if (obstacle_.enabled()) contact_ = obstacle_.contact(truth_.position_rad, truth_.velocity_rad_s);
  measured_torque_ = over_tick;
  ++tick_;
  promoteUpTo(tick_ * period_ns_);
  measure();
}

void SimulatedArm::brake() {
  release();
  measured_torque_.setZero();
  truth_.velocity_rad_s.setZero();
  ++tick_;
  measure();
}

void SimulatedArm::measure() {
  measured_ = truth_;
  for (int i = 0; i < kNumJoints; ++i) {
    double& q = measured_.position_rad[i];
    if (encoder_step_rad_ > 0.0) q = std::round(q / encoder_step_rad_) * encoder_step_rad_;
    if (deviations_.position_noise_rad > 0.0) q += deviations_.position_noise_rad * normal_(rng_);
    if (deviations_.velocity_noise_rad_s > 0.0) {
      measured_.velocity_rad_s[i] += deviations_.velocity_noise_rad_s * normal_(rng_);
    }
  }
}

}  // namespace arm
