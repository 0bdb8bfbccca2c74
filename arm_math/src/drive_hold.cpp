#include "arm_math/drive_hold.hpp"

namespace arm {

JointVector setHoldGains(ActuatorCommand& command, const DynamicsModel& model, const JointVector& q,
                         const DriveHoldGains& gains, bool stiff) noexcept {
  const JointVector inertia = model.massMatrix(q).diagonal();
  command.damping_Nm_s_rad = inertia * gains.damping_per_s;
  const double w2 = gains.frequency_rad_s * gains.frequency_rad_s;
  command.stiffness_Nm_rad = stiff ? JointVector(inertia * w2) : JointVector::Zero();
  return inertia;
}

ActuatorCommand positionHold(const DynamicsModel& model, const JointVector& q, const DriveHoldGains& gains) noexcept {
  ActuatorCommand hold;
  setHoldGains(hold, model, q, gains, /*stiff=*/true);
  hold.position_ref_rad = q;
  hold.torque_Nm = model.motionBias(q, JointVector::Zero());  // gravity alone, at rest
  return hold;
}

}  // namespace arm
