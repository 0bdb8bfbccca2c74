#pragma once
// The configured control law per joint (controller.law): "lecture", the course's P -> PI cascade bit
// for bit, or "computed_torque" on the controller's model of the arm ([dynamics]).
#include <memory>
#include <optional>

#include "arm_math/computed_torque_control.hpp"
#include "arm_math/joint_control.hpp"
#include "arm_math/motion_settings.hpp"

namespace arm {

class JointLaw {
 public:
  explicit JointLaw(const MotionControllerConfig& config);

  ControlLaw law() const { return law_; }
  // Whether the law uses the reference's velocity and acceleration (else only its position is computed).
  bool usesFeedForward() const { return law_ == ControlLaw::ComputedTorque; }
  const JointVector& positionGain() const { return position_gain_; }

  // The command for the actuators: pure torque, or with controller.computed_torque.drive_impedance the drives'
  // share of the loop and the feed-forward.
  ActuatorCommand update(const JointReference& ref, const JointVector& q, const JointVector& w, double dt_s);
  // Bumpless start: the next update for this state and reference, at zero velocity error, gives `torque_Nm`.
  void initialize(const JointVector& torque_Nm, const JointReference& ref, const JointVector& q, const JointVector& w);

 private:
  ControlLaw law_;
  JointVector position_gain_;
  JointControl lecture_;
  std::optional<ComputedTorqueControl> computed_torque_;
};

}  // namespace arm
