#include "joint_law.hpp"

namespace arm {

JointLaw::JointLaw(const MotionControllerConfig& config)
    : law_(config.motion.law), lecture_(config.motion.joint_control) {
  const JointControlConfig& jc = config.motion.joint_control;
  if (law_ == ControlLaw::ComputedTorque) {
    std::shared_ptr<const DynamicsModel> model = makeDynamicsModel(config.dynamics);
    computed_torque_.emplace(config.motion.computed_torque, jc.velocity_max_rad_s, jc.velocity.torque_max_Nm,
                             std::move(model));
    position_gain_ = config.motion.computed_torque.positionGain();
  } else {
    position_gain_ = jc.position_kp;
  }
}

ActuatorCommand JointLaw::update(const JointReference& ref, const JointVector& q, const JointVector& w, double dt_s) {
  if (computed_torque_) return computed_torque_->updateCommand(ref, q, w, dt_s);
  return ActuatorCommand::pureTorque(lecture_.update(ref.position_rad, q, w, dt_s));
}

void JointLaw::initialize(const JointVector& torque_Nm, const JointReference& ref, const JointVector& q,
                          const JointVector& w) {
  if (computed_torque_) return computed_torque_->initialize(torque_Nm, ref, q, w);
  lecture_.initialize(torque_Nm, ref.position_rad, q, w);
}

}  // namespace arm
