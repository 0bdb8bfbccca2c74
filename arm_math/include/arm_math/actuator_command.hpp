#pragma once
// What the actuators are told each tick: a feed-forward torque and, optionally, an impedance that the drive
// closes itself at its own rate (tens of kHz on a real drive), around a reference:
//   tau = torque + stiffness (position_ref - q) + damping (velocity_ref - w)
// Stiffness and damping zero is pure torque. Joint side: rad, rad/s, N m, N m/rad, N m s/rad.
#include "arm_math/types.hpp"

namespace arm {

struct ActuatorCommand {
  JointVector torque_Nm = JointVector::Zero();
  JointVector position_ref_rad = JointVector::Zero();
  JointVector velocity_ref_rad_s = JointVector::Zero();
  JointVector stiffness_Nm_rad = JointVector::Zero();
  JointVector damping_Nm_s_rad = JointVector::Zero();

  static ActuatorCommand pureTorque(const JointVector& torque_Nm) {
    ActuatorCommand c;
    c.torque_Nm = torque_Nm;
    return c;
  }
  bool hasImpedance(int joint) const { return stiffness_Nm_rad[joint] != 0.0 || damping_Nm_s_rad[joint] != 0.0; }
  bool hasImpedance() const { return hasImpedance(0) || hasImpedance(1) || hasImpedance(2); }
  // The torque the drives give at the state (q, w), before any limit.
  JointVector effortAt(const JointVector& q, const JointVector& w) const {
    return torque_Nm + stiffness_Nm_rad.cwiseProduct(position_ref_rad - q) +
           damping_Nm_s_rad.cwiseProduct(velocity_ref_rad_s - w);
  }
  // Joint `joint` told to give a plain torque, its impedance dropped.
  void setPureTorque(int joint, double torque) {
    torque_Nm[joint] = torque;
    position_ref_rad[joint] = velocity_ref_rad_s[joint] = stiffness_Nm_rad[joint] = damping_Nm_s_rad[joint] = 0.0;
  }
};

}  // namespace arm
