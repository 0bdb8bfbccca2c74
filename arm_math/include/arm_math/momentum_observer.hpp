#pragma once
// The generalized-momentum observer (De Luca and Mattone): an estimate r of the external torque from the model,
// the applied torque, q and q', with no acceleration, that follows r' = K (tau_ext - r).
// notes/reflexes-and-identification.md has the continuous form, r = K [p - integral(tau + C'q' - g - f + r) - p(0)].
// Discrete here, and exact for the model's own integrator: over each tick the integral of the model's momentum rate
// is what the model's step makes of the last state under the applied torque, so
//   e(k) = (M(q) q' - M(q^) q'^) / T,  with (q^, q'^) = step(last state, applied torque),
// is the external torque over the tick (0.0 exactly, with an exact model and no external torque), and
//   r(k) = r(k-1) + (1 - exp(-K T)) (e(k) - r(k-1))
// is the exact discrete first-order response to it: a step crosses half its height after ln 2 / K.
// No allocation, no exception.
#include "arm_math/dynamics_model.hpp"

namespace arm {

struct MomentumObserverConfig {
  double gain_per_s = 50.0;  // K: 50 to 100 s^-1 is usual (libfranka, UR, Sai2)
  double period_s = 0.001;   // the model's step: one tick of the loop
};

class MomentumObserver {
 public:
  // The model must outlive the observer. Throws std::invalid_argument for a gain or period that is not positive.
  MomentumObserver(const DynamicsModel& model, const MomentumObserverConfig& config);

  // Starts afresh at this state: the estimate is zero.
  void reset(const JointVector& q, const JointVector& w) noexcept;
  // The state after a gap (a lost state): the next tick is predicted from it, and the estimate kept.
  void reanchor(const JointVector& q, const JointVector& w) noexcept;
  // One tick: the state measured now and the torque that acted over the tick since the last state. Returns the
  // estimate of the external torque. Before any reset, it resets at this state and returns zero.
  const JointVector& update(const JointVector& q, const JointVector& w, const JointVector& torque_Nm) noexcept;

  const JointVector& externalTorque() const noexcept { return estimate_Nm_; }
  // The last tick's external torque before the low-pass: e(k) above.
  const JointVector& innovation() const noexcept { return innovation_Nm_; }
  const MomentumObserverConfig& config() const noexcept { return config_; }

 private:
  const DynamicsModel* model_;
  MomentumObserverConfig config_;
  double blend_;  // 1 - exp(-K T)
  bool has_state_ = false;
  JointState last_;
  JointVector estimate_Nm_ = JointVector::Zero();
  JointVector innovation_Nm_ = JointVector::Zero();
};

}  // namespace arm
