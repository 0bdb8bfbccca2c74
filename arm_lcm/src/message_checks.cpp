#include "arm_lcm/message_checks.hpp"

#include "arm_math/types.hpp"

namespace arm {

const char* toString(DropReason reason) {
  switch (reason) {
    case DropReason::Undecodable: return "bytes that do not decode";
    case DropReason::WrongSize: return "wrong num_joints";
    case DropReason::NonFinite: return "NaN or Inf value";
    case DropReason::OutOfRange: return "a field out of its range";
    case DropReason::NotIncreasing: return "seq or utime not increasing";
  }
  return "unknown";
}

std::optional<DropReason> check(const arm::joint_state_t& state) {
  if (state.num_joints != kNumJoints) return DropReason::WrongSize;
  if (!allFinite(state.position) || !allFinite(state.velocity) || !allFinite(state.torque)) {
    return DropReason::NonFinite;
  }
  if (state.seq < 0 || state.utime < 0 || state.command_seq < -1) return DropReason::OutOfRange;
  return std::nullopt;
}

std::optional<DropReason> check(const arm::joint_command_t& command) {
  if (command.num_joints != kNumJoints) return DropReason::WrongSize;
  if (!allFinite(command.torque) || !allFinite(command.position_ref) || !allFinite(command.velocity_ref) ||
      !allFinite(command.stiffness) || !allFinite(command.damping)) {
    return DropReason::NonFinite;
  }
  if (command.seq < 0 || command.state_seq < 0 || command.utime < 0) return DropReason::OutOfRange;
  // A negative gain pushes the joint away from its reference. Bounds far beyond any drive keep the effort's
  // arithmetic finite: 1e7 N m/rad times 1e4 rad.
  constexpr double kMaxGain = 1e7;
  constexpr double kMaxReference = 1e4;
  for (int i = 0; i < kNumJoints; ++i) {
    const auto j = static_cast<size_t>(i);
    if (command.stiffness[j] < 0.0 || command.damping[j] < 0.0) return DropReason::OutOfRange;
    if (command.stiffness[j] > kMaxGain || command.damping[j] > kMaxGain) return DropReason::OutOfRange;
    if (std::abs(command.position_ref[j]) > kMaxReference || std::abs(command.velocity_ref[j]) > kMaxReference) {
      return DropReason::OutOfRange;
    }
  }
  return std::nullopt;
}

std::optional<DropReason> check(const arm::joint_target_t& target) {
  if (target.num_joints != kNumJoints) return DropReason::WrongSize;
  if (!allFinite(target.position)) return DropReason::NonFinite;
  if (target.utime <= 0) return DropReason::OutOfRange;  // 0 means "no target" in the status
  return std::nullopt;
}

std::optional<DropReason> check(const arm::pose_target_t& target) {
  if (!std::isfinite(target.x) || !std::isfinite(target.y) || !std::isfinite(target.alpha)) {
    return DropReason::NonFinite;
  }
  if (target.utime <= 0 || target.elbow < arm::pose_target_t::ELBOW_DEFAULT ||
      target.elbow > arm::pose_target_t::ELBOW_NEAREST) {
    return DropReason::OutOfRange;
  }
  return std::nullopt;
}

std::optional<DropReason> check(const arm::motion_command_t& command) {
  if (command.action == arm::motion_command_t::SET_SPEED && !std::isfinite(command.speed)) {
    return DropReason::NonFinite;
  }
  if (command.utime <= 0 || command.action < arm::motion_command_t::STOP ||
      command.action > arm::motion_command_t::RECOVER) {
    return DropReason::OutOfRange;
  }
  return std::nullopt;
}

std::optional<DropReason> check(const arm::drive_torque_t& report) {
  if (!std::isfinite(report.torque) || !std::isfinite(report.torque_target)) return DropReason::NonFinite;
  if (report.joint < 0 || report.joint >= kNumJoints || report.state_seq < -1 || report.utime < 0) {
    return DropReason::OutOfRange;
  }
  return std::nullopt;
}

}  // namespace arm
