#include "jog_law.hpp"

#include <algorithm>
#include <cmath>

namespace arm::armctl {

JogLaw::JogLaw(const SystemConfig& config, const JogSettings& jog, const JointVector& q_start)
    : jog_(jog),
      q_start_(q_start),
      kp_(config.controller.computed_torque.positionGain()),
      kv_(config.controller.computed_torque.velocityGain()),
      limit_Nm_(config.can.torque_limits_Nm.cwiseMin(config.controller.joint_control.velocity.torque_max_Nm)),
      model_(makeDynamicsModel(config.dynamics)) {
  limit_Nm_[jog.joint] = std::min(limit_Nm_[jog.joint], jog.torque_limit_Nm);
}

double JogLaw::durationS() const { return std::abs(jog_.delta_rad) / jog_.speed_rad_s; }

JointVector JogLaw::reference(double t_s) const {
  JointVector q_ref = q_start_;
  const double travelled = std::min(t_s * jog_.speed_rad_s, std::abs(jog_.delta_rad));
  q_ref[jog_.joint] += std::copysign(travelled, jog_.delta_rad);
  return q_ref;
}

JointVector JogLaw::torque(const JointVector& q, const JointVector& w, double t_s) const {
  const JointVector q_ref = reference(t_s);
  JointVector w_ref = JointVector::Zero();
  if (t_s < durationS()) w_ref[jog_.joint] = std::copysign(jog_.speed_rad_s, jog_.delta_rad);
  const JointMatrix mass = model_->massMatrix(q);
  const JointVector gravity = model_->motionBias(q, JointVector::Zero());
  const JointVector a = kv_.cwiseProduct(w_ref + kp_.cwiseProduct(q_ref - q) - w);
  return (mass * a + gravity).cwiseMax(-limit_Nm_).cwiseMin(limit_Nm_);
}

bool JogLaw::lost(const JointVector& q, double t_s) const {
  return (q - reference(t_s)).cwiseAbs().maxCoeff() > kLostRad;
}

bool JogLaw::arrived(const JointVector& q, const JointVector& w, double tolerance_rad) const {
  const double end = q_start_[jog_.joint] + jog_.delta_rad;
  return std::abs(q[jog_.joint] - end) <= tolerance_rad && w.cwiseAbs().maxCoeff() < 0.01;
}

}  // namespace arm::armctl
