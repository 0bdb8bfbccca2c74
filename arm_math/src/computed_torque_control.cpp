#include "arm_math/computed_torque_control.hpp"

#include <Eigen/Cholesky>

namespace arm {

ComputedTorqueControl::ComputedTorqueControl(const ComputedTorqueConfig& config, const JointVector& velocity_max_rad_s,
                                             const JointVector& torque_max_Nm,
                                             std::shared_ptr<const DynamicsModel> model)
    : kp_(config.positionGain()),
      kv_(config.velocityGain()),
      ki_(config.integralGain()),
      drive_impedance_(config.drive_impedance),
      velocity_max_rad_s_(velocity_max_rad_s),
      torque_max_Nm_(torque_max_Nm),
      model_(std::move(model)) {}

JointVector ComputedTorqueControl::velocityReference(const JointReference& ref, const JointVector& q) const {
  const JointVector w_ref = ref.velocity_rad_s + kp_.cwiseProduct(ref.position_rad - q);
  return w_ref.cwiseMax(-velocity_max_rad_s_).cwiseMin(velocity_max_rad_s_);
}

JointVector ComputedTorqueControl::update(const JointReference& ref, const JointVector& q, const JointVector& w,
                                          double dt_s) {
  const JointVector w_ref = velocityReference(ref, q);
  const JointVector e = w_ref - w;
  const JointMatrix mass = model_->massMatrix(q);
  const JointVector bias = model_->motionBias(q, w) + model_->friction(w_ref);
  const JointVector candidate = integral_ + e * dt_s;
  const JointVector wanted =
      mass * (ref.acceleration_rad_s2 + kv_.cwiseProduct(e) + ki_.cwiseProduct(candidate)) + bias;
  for (int i = 0; i < kNumJoints; ++i) {
    const bool pushing_past_limit = (wanted[i] > torque_max_Nm_[i] && e[i] > 0.0) ||
                                    (wanted[i] < -torque_max_Nm_[i] && e[i] < 0.0);
    if (!pushing_past_limit) integral_[i] = candidate[i];
  }
  const JointVector torque =
      mass * (ref.acceleration_rad_s2 + kv_.cwiseProduct(e) + ki_.cwiseProduct(integral_)) + bias;
  return torque.cwiseMax(-torque_max_Nm_).cwiseMin(torque_max_Nm_);
}

ActuatorCommand ComputedTorqueControl::updateCommand(const JointReference& ref, const JointVector& q,
                                                    const JointVector& w, double dt_s) {
  if (!drive_impedance_) return ActuatorCommand::pureTorque(update(ref, q, w, dt_s));
  update(ref, q, w, dt_s);  // the whole law once: its integrator, with its anti-windup
  const JointMatrix mass = model_->massMatrix(q);
  ActuatorCommand c;
  c.position_ref_rad = ref.position_rad;
  c.velocity_ref_rad_s = ref.velocity_rad_s;
  for (int i = 0; i < kNumJoints; ++i) {
    c.damping_Nm_s_rad[i] = mass(i, i) * kv_[i];
    c.stiffness_Nm_rad[i] = c.damping_Nm_s_rad[i] * kp_[i];
  }
  // Only what does not feed back the measured velocity: a term on it would be a late feedback again. The bias is
  // taken at the reference's velocity, and the PD's coupling through M^'s off-diagonal terms is left to the
  // integrator, as a disturbance.
  const JointVector feed_forward = mass * (ref.acceleration_rad_s2 + ki_.cwiseProduct(integral_)) +
                                   model_->motionBias(q, ref.velocity_rad_s) + model_->friction(ref.velocity_rad_s);
  c.torque_Nm = feed_forward.cwiseMax(-torque_max_Nm_).cwiseMin(torque_max_Nm_);
  return c;
}

void ComputedTorqueControl::initialize(const JointVector& torque_Nm, const JointReference& ref, const JointVector& q,
                                       const JointVector& w) {
  const JointVector target = torque_Nm.cwiseMax(-torque_max_Nm_).cwiseMin(torque_max_Nm_);
  const JointVector w_ref = velocityReference(ref, q);
  const JointVector e = w_ref - w;
  const JointVector bias = model_->motionBias(q, w) + model_->friction(w_ref);
  const JointVector acceleration = model_->massMatrix(q).llt().solve(target - bias);
  for (int i = 0; i < kNumJoints; ++i) {
    integral_[i] = ki_[i] != 0.0 ? (acceleration[i] - ref.acceleration_rad_s2[i] - kv_[i] * e[i]) / ki_[i] : 0.0;
  }
}

}  // namespace arm
