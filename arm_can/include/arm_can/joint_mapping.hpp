#pragma once
// Joint side (rad, rad/s, N m) <-> motor side (turns, turns/s, N m) for one axis behind a gearbox:
//   motor_turns = zero_offset + direction * gear * q / (2 pi)
//   motor_torque = direction * joint_torque / gear    (an ideal gearbox)
#include <cstddef>
#include <cstdint>

namespace arm::can {

struct AxisMapping {
  uint8_t node_id = 0;
  double gear_ratio = 1.0;  // motor turns per joint turn
  int direction = 1;        // +1 or -1
  double zero_offset_turns = 0.0;
  double torque_limit_Nm = 20.0;  // joint side
};

inline constexpr double kRadPerTurn = 6.283185307179586476925286766559;

// Joint `joint`'s mapping from the [can] section of the config (arm::CanConfig; a template so that
// this library does not depend on the config's).
template <class CanConfig>
AxisMapping axisMapping(const CanConfig& can, int joint) {
  const auto j = static_cast<size_t>(joint);
  return {static_cast<uint8_t>(can.node_ids[j]), can.gear_ratios[joint], can.directions[j],
          can.zero_offsets_turns[joint], can.torque_limits_Nm[joint]};
}

inline double motorTurns(const AxisMapping& m, double q_rad) {
  return m.zero_offset_turns + m.direction * m.gear_ratio * q_rad / kRadPerTurn;
}
inline double jointAngle(const AxisMapping& m, double motor_turns) {
  return m.direction * (motor_turns - m.zero_offset_turns) * kRadPerTurn / m.gear_ratio;
}
inline double motorVelocity(const AxisMapping& m, double w_rad_s) {
  return m.direction * m.gear_ratio * w_rad_s / kRadPerTurn;
}
inline double jointVelocity(const AxisMapping& m, double motor_turns_s) {
  return m.direction * motor_turns_s * kRadPerTurn / m.gear_ratio;
}
inline double motorTorque(const AxisMapping& m, double joint_torque_Nm) {
  return m.direction * joint_torque_Nm / m.gear_ratio;
}
inline double jointTorque(const AxisMapping& m, double motor_torque_Nm) {
  return m.direction * m.gear_ratio * motor_torque_Nm;
}
// A joint stiffness K [N m/rad] seen from the motor, per turn: the gearbox divides the torque by the ratio and
// multiplies the angle by it, so K / ratio^2 per motor radian. The direction cancels. Damping maps the same way.
inline double motorGain(const AxisMapping& m, double joint_gain_per_rad) {
  return joint_gain_per_rad * kRadPerTurn / (m.gear_ratio * m.gear_ratio);
}
inline double jointGain(const AxisMapping& m, double motor_gain_per_turn) {
  return motor_gain_per_turn * m.gear_ratio * m.gear_ratio / kRadPerTurn;
}

}  // namespace arm::can
