#pragma once
// Between the checked control messages and the maths' types, both ways: messages sized for the arm once, filled in
// place each tick, and read into fixed-size vectors. Only a message that passed message_checks.hpp is read here.
#include <arm/joint_command_t.hpp>
#include <arm/joint_state_t.hpp>

#include <cstddef>
#include <initializer_list>
#include <vector>

#include "arm_math/actuator_command.hpp"
#include "arm_math/types.hpp"

namespace arm {

// A state message with its arrays sized for the arm, to be filled in place each tick (no allocation).
inline void sizeForTheArm(arm::joint_state_t& m) {
  m.num_joints = kNumJoints;
  m.position.assign(kNumJoints, 0.0);
  m.velocity.assign(kNumJoints, 0.0);
  m.torque.assign(kNumJoints, 0.0);
}

// A command message with every array sized for `joints` joints and zero: pure torque, no drive-side impedance.
// lcm-gen's encoder reads num_joints values from each array, so each one must be this long.
inline void sizeForJoints(arm::joint_command_t& m, int joints) {
  const auto n = static_cast<size_t>(joints < 0 ? 0 : joints);
  m.num_joints = joints;
  for (auto* values : {&m.torque, &m.position_ref, &m.velocity_ref, &m.stiffness, &m.damping}) values->assign(n, 0.0);
}
inline void sizeForTheArm(arm::joint_command_t& m) { sizeForJoints(m, kNumJoints); }

// Copies a checked message's array into a fixed-size vector.
inline JointVector toJointVector(const std::vector<double>& values) { return {values[0], values[1], values[2]}; }

// A checked command's torque and drive-side impedance.
inline ActuatorCommand toActuatorCommand(const arm::joint_command_t& m) {
  return {toJointVector(m.torque), toJointVector(m.position_ref), toJointVector(m.velocity_ref),
          toJointVector(m.stiffness), toJointVector(m.damping)};
}
// Into a message sized for the arm (sizeForTheArm): no allocation.
inline void fill(arm::joint_command_t& m, const ActuatorCommand& c) {
  for (int i = 0; i < kNumJoints; ++i) {
    const auto j = static_cast<size_t>(i);
    m.torque[j] = c.torque_Nm[i];
    m.position_ref[j] = c.position_ref_rad[i];
    m.velocity_ref[j] = c.velocity_ref_rad_s[i];
    m.stiffness[j] = c.stiffness_Nm_rad[i];
    m.damping[j] = c.damping_Nm_s_rad[i];
  }
}

}  // namespace arm
