#include "arm_math/momentum_observer.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace arm {

MomentumObserver::MomentumObserver(const DynamicsModel& model, const MomentumObserverConfig& config)
    : model_(&model), config_(config), blend_(0.0) {
  if (!(config.gain_per_s > 0.0) || !std::isfinite(config.gain_per_s)) {
    throw std::invalid_argument("momentum observer: expected a gain > 0 per s, received " +
                                std::to_string(config.gain_per_s));
  }
  if (!(config.period_s > 0.0) || !std::isfinite(config.period_s)) {
    throw std::invalid_argument("momentum observer: expected a period > 0 s, received " +
                                std::to_string(config.period_s));
  }
  blend_ = -std::expm1(-config.gain_per_s * config.period_s);
}

void MomentumObserver::reset(const JointVector& q, const JointVector& w) noexcept {
  reanchor(q, w);
  estimate_Nm_.setZero();
  innovation_Nm_.setZero();
}

void MomentumObserver::reanchor(const JointVector& q, const JointVector& w) noexcept {
  last_.position_rad = q;
  last_.velocity_rad_s = w;
  has_state_ = true;
}

const JointVector& MomentumObserver::update(const JointVector& q, const JointVector& w,
                                            const JointVector& torque_Nm) noexcept {
  if (!has_state_) {
    reset(q, w);
    return estimate_Nm_;
  }
  JointState predicted = last_;
  model_->step(predicted, torque_Nm);
  const JointVector momentum = model_->massMatrix(q) * w;
  const JointVector predicted_momentum = model_->massMatrix(predicted.position_rad) * predicted.velocity_rad_s;
  innovation_Nm_ = (momentum - predicted_momentum) / config_.period_s;
  estimate_Nm_ += blend_ * (innovation_Nm_ - estimate_Nm_);
  last_.position_rad = q;
  last_.velocity_rad_s = w;
  return estimate_Nm_;
}

}  // namespace arm
