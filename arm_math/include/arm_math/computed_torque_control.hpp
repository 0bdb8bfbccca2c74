#pragma once
// Computed-torque control per tick (law "computed_torque"): the lecture's position loop with velocity
// feed-forward, a velocity PI in acceleration units with the trajectory's acceleration fed forward, and
// the torque from the controller's model of the arm:
//   w_ref = sat(w_ff + kp (q_ref - q), +-w_max)
//   a     = a_ff + kv (w_ref - w) + ki integral(w_ref - w)
//   tau   = sat(M^(q) a + c^(q, w) + g^(q) + f^(w_ref), +-T_max)
// The model cancels inertia, coupling, gravity and friction, so each joint's velocity loop is an
// integrator whatever its inertia: the gains are bandwidths, the same for a heavy joint and a light one.
// Friction is compensated at the velocity the loop asks for, not the measured one: a Coulomb term on a
// noisy measured speed near zero, if the model overestimates it, pushes the joint away from rest and makes
// it hunt round its hold point.
//
// With drive_impedance, the stiff part of the loop goes to the drives, which close it on their own fresh state at
// their own rate: each joint's position and velocity gains, times its own inertia M^_ii(q), become the drive's
// stiffness K = M^_ii kv kp and damping D = M^_ii kv around (q_ref, w_ff). The feed-forward torque keeps the rest,
// computed here at the reference's velocity: M^ (a_ff + ki integral) + c^(q, w_ff) + g^ + f^(w_ff). The PD's
// coupling through M^'s off-diagonal terms is left out (a feedback of the measured velocity, it would be late
// again): the integrator takes it as a disturbance. With delay, only the smooth feed-forward is late.
#include <memory>

#include "arm_math/actuator_command.hpp"
#include "arm_math/dynamics_model.hpp"

namespace arm {

struct JointReference {
  JointVector position_rad = JointVector::Zero();
  JointVector velocity_rad_s = JointVector::Zero();      // feed-forward
  JointVector acceleration_rad_s2 = JointVector::Zero(); // feed-forward
};

struct ComputedTorqueConfig {
  JointVector position_bandwidth_hz = JointVector::Constant(4.0);   // kp = 2 pi f
  JointVector velocity_bandwidth_hz = JointVector::Constant(20.0);  // kv = 2 pi f
  JointVector integral_bandwidth_hz = JointVector::Constant(2.0);   // ki = kv 2 pi f: the PI's zero

  JointVector positionGain() const { return kTwoPi * position_bandwidth_hz; }  // 1/s
  JointVector velocityGain() const { return kTwoPi * velocity_bandwidth_hz; }  // 1/s
  JointVector integralGain() const { return velocityGain().cwiseProduct(kTwoPi * integral_bandwidth_hz); }  // 1/s^2
  bool drive_impedance = false;  // the position and velocity loops closed by the drives (see above)

  static constexpr double kTwoPi = 6.283185307179586;
};

class ComputedTorqueControl {
 public:
  ComputedTorqueControl(const ComputedTorqueConfig& config, const JointVector& velocity_max_rad_s,
                        const JointVector& torque_max_Nm, std::shared_ptr<const DynamicsModel> model);

  JointVector velocityReference(const JointReference& ref, const JointVector& q) const;
  // One tick: the torque for the reference and the measured state. Where a joint's torque is on its limit
  // and the error pushes further, its integrator stops (anti-windup on the torque limit).
  JointVector update(const JointReference& ref, const JointVector& q, const JointVector& w, double dt_s);
  // The same tick as a command for the actuators: pure torque, or with drive_impedance the drive's share.
  ActuatorCommand updateCommand(const JointReference& ref, const JointVector& q, const JointVector& w, double dt_s);
  // Bumpless start: the integrators are set so that this state, at zero error, gives `torque_Nm`.
  void initialize(const JointVector& torque_Nm, const JointReference& ref, const JointVector& q, const JointVector& w);
  void reset() { integral_.setZero(); }

  const JointVector& integral() const { return integral_; }
  const DynamicsModel& model() const { return *model_; }

 private:
  JointVector kp_, kv_, ki_;
  bool drive_impedance_;
  JointVector velocity_max_rad_s_;
  JointVector torque_max_Nm_;
  std::shared_ptr<const DynamicsModel> model_;
  JointVector integral_ = JointVector::Zero();  // integral of the velocity error [rad]
};

}  // namespace arm
