#include "odrive_emulator.hpp"

#include <cmath>
#include <cstdio>

#include "arm_loop/clock.hpp"

namespace arm {

namespace odrive = can::odrive;

OdriveEmulator::OdriveEmulator(const DriveEmulatorConfig& drives, const CanConfig& can_config, can::CanBus& can,
                               const JointVector& joint_velocity_limit_rad_s)
    : can_(can),
      watchdog_ns_(msToNs(drives.watchdog_timeout_ms)),
      torques_period_ns_(msToNs(drives.torques_msg_rate_ms)) {
  for (int i = 0; i < kNumJoints; ++i) {
    EmulatedAxis& axis = axes_[static_cast<size_t>(i)];
    axis.mapping = can::axisMapping(can_config, i);
    const double vel_limit_turns_s =
        std::abs(can::motorVelocity(axis.mapping, drives.vel_limit_share * joint_velocity_limit_rad_s[i]));
    axis.overspeed_turns_s = drives.vel_limit_tolerance * vel_limit_turns_s;
  }
}

void OdriveEmulator::send(const can::CanFrame& frame) {
  if (can_.send(frame)) {
    ++frames_sent_;
  } else {
    ++send_failures_;
  }
}

void OdriveEmulator::disarm(EmulatedAxis& axis, uint32_t reason) {
  axis.errors |= reason;
  axis.disarm_reason = reason;
  axis.state = odrive::AxisState::Idle;
  axis.input_torque_Nm = 0.0;
}

void OdriveEmulator::onFrame(const can::CanFrame& frame, int64_t now_ns) {
  if (frame.error) return;
  EmulatedAxis* axis = nullptr;
  for (EmulatedAxis& a : axes_) {
    if (a.mapping.node_id == odrive::nodeOf(frame.id) && !a.silent) axis = &a;
  }
  if (axis == nullptr) return;
  ++frames_received_;
  const uint8_t node = axis->mapping.node_id;
  switch (static_cast<odrive::Cmd>(odrive::cmdOf(frame.id))) {
    case odrive::Cmd::SetInputTorque:
      if (const auto torque = odrive::decodeSetInputTorque(frame)) {
        axis->input_torque_Nm = *torque;
        axis->torque_since_estimate = true;
        last_torque_axis_ = static_cast<int>(axis - axes_.data());
      }
      break;
    case odrive::Cmd::SetInputPos:
      if (const auto input = odrive::decodeSetInputPos(frame)) {
        axis->input_pos = *input;
        axis->torque_since_estimate = true;
        last_torque_axis_ = static_cast<int>(axis - axes_.data());
      }
      break;
    case odrive::Cmd::SetPosGain:
      if (const auto gain = odrive::decodeSetPosGain(frame)) axis->pos_gain = *gain;
      break;
    case odrive::Cmd::SetVelGains:
      if (const auto gains = odrive::decodeSetVelGains(frame)) axis->vel_gain = gains->vel_gain;
      break;
    case odrive::Cmd::SetAxisState:
      if (const auto state = odrive::decodeSetAxisState(frame)) {
        if (*state == odrive::AxisState::ClosedLoopControl && axis->errors != 0) break;  // ODrive refuses to arm
        if (*state == odrive::AxisState::FullCalibrationSequence) {
          if (axis->errors != 0 || axis->state == odrive::AxisState::ClosedLoopControl) break;
          axis->state = *state;
          axis->calibrated_at_ns = now_ns + kCalibration_ns;
          break;
        }
        axis->state = *state == odrive::AxisState::ClosedLoopControl ? *state : odrive::AxisState::Idle;
        axis->input_torque_Nm = 0.0;
      }
      break;
    case odrive::Cmd::SetControllerMode:
      if (const auto modes = odrive::decodeSetControllerMode(frame)) axis->control_mode = modes->first;
      break;
    case odrive::Cmd::Estop:
      disarm(*axis, odrive::error::kEstopRequested);
      break;
    case odrive::Cmd::ClearErrors:
      if (odrive::decodeClearErrors(frame)) {
        axis->errors = 0;
        axis->disarm_reason = 0;
      }
      break;
    case odrive::Cmd::GetError:
      if (frame.rtr) send(odrive::encodeErrorStatus(node, {axis->errors, axis->disarm_reason}));
      break;
    case odrive::Cmd::GetTorques:
      if (!odrive::isGetTorquesRequest(frame)) return;  // a report: another emulator's
      sendTorques(*axis);
      break;
    default:
      return;  // our own kind of frames (heartbeats, estimates) from another emulator: no feeding
  }
  axis->last_rx_ns = now_ns;
}

ActuatorCommand OdriveEmulator::actuation(int64_t now_ns) {
  ActuatorCommand out;
  for (int i = 0; i < kNumJoints; ++i) {
    EmulatedAxis& axis = axes_[static_cast<size_t>(i)];
    if (axis.state == odrive::AxisState::FullCalibrationSequence && now_ns >= axis.calibrated_at_ns) {
      axis.state = odrive::AxisState::Idle;  // done: ODrive goes back to IDLE
    }
    if (axis.state != odrive::AxisState::ClosedLoopControl) continue;
    if (axis.last_rx_ns < 0 || now_ns - axis.last_rx_ns > watchdog_ns_) {
      disarm(axis, odrive::error::kWatchdogTimerExpired);
      continue;
    }
    if (axis.silent) continue;
    const can::AxisMapping& m = axis.mapping;
    if (axis.control_mode == odrive::ControlMode::TorqueControl) {
      out.torque_Nm[i] = can::jointTorque(m, axis.input_torque_Nm);
    } else if (axis.control_mode == odrive::ControlMode::PositionControl) {
      out.torque_Nm[i] = can::jointTorque(m, axis.input_pos.torque_ff_Nm);
      out.position_ref_rad[i] = can::jointAngle(m, axis.input_pos.position_turns);
      out.velocity_ref_rad_s[i] = can::jointVelocity(m, axis.input_pos.velocity_ff_turns_s);
      out.stiffness_Nm_rad[i] = can::jointGain(m, axis.pos_gain * axis.vel_gain);
      out.damping_Nm_s_rad[i] = can::jointGain(m, axis.vel_gain);
    }
  }
  return out;
}

void OdriveEmulator::stepped(const JointState& measured) {
  for (int i = 0; i < kNumJoints; ++i) {
    EmulatedAxis& axis = axes_[static_cast<size_t>(i)];
    if (axis.state != odrive::AxisState::ClosedLoopControl || axis.silent || axis.overspeed_turns_s <= 0.0) continue;
    if (std::abs(can::motorVelocity(axis.mapping, measured.velocity_rad_s[i])) > axis.overspeed_turns_s) {
      disarm(axis, odrive::error::kVelocityLimitViolation);
    }
  }
}

int OdriveEmulator::armedAxes() const {
  int armed = 0;
  for (const EmulatedAxis& axis : axes_) {
    armed += axis.state == odrive::AxisState::ClosedLoopControl && !axis.silent ? 1 : 0;
  }
  return armed;
}

bool OdriveEmulator::torqueRoundComplete() const {
  int last_armed = -1;
  for (int i = 0; i < kNumJoints; ++i) {
    const EmulatedAxis& axis = axes_[static_cast<size_t>(i)];
    if (axis.state != odrive::AxisState::ClosedLoopControl || axis.silent) continue;
    if (!axis.torque_since_estimate) return false;
    last_armed = i;
  }
  return last_armed >= 0 && last_torque_axis_ == last_armed;
}

void OdriveEmulator::sendEncoderEstimates(const JointState& state) {
  for (int i = 0; i < kNumJoints; ++i) {
    EmulatedAxis& axis = axes_[static_cast<size_t>(i)];
    axis.torque_since_estimate = false;
    if (axis.silent) continue;
    send(odrive::encodeEncoderEstimates(
        axis.mapping.node_id, {static_cast<float>(can::motorTurns(axis.mapping, state.position_rad[i])),
                               static_cast<float>(can::motorVelocity(axis.mapping, state.velocity_rad_s[i]))}));
  }
}

int OdriveEmulator::describeAxis(int joint, char* out, size_t room) const {
  const EmulatedAxis& a = axis(joint);
  const bool errors = a.errors != 0;
  return std::snprintf(out, room, "node %d %s%s%s%s%s", a.mapping.node_id, odrive::toString(a.state),
                       errors ? " (" : "", errors ? odrive::describeErrors(a.errors).c_str() : "", errors ? ")" : "",
                       a.silent ? " SILENT" : "");
}

void OdriveEmulator::sendTorques(const EmulatedAxis& axis) {
  // The input torque of the axis's mode: Set_Input_Torque's, or Set_Input_Pos's feed-forward (ODrive keeps one
  // input_torque for both).
  const double target_Nm = axis.control_mode == odrive::ControlMode::PositionControl ? axis.input_pos.torque_ff_Nm
                                                                                      : axis.input_torque_Nm;
  send(odrive::encodeTorques(axis.mapping.node_id,
                             {static_cast<float>(target_Nm), static_cast<float>(axis.torque_estimate_Nm)}));
}

void OdriveEmulator::sendTorqueReports(const JointVector& applied_Nm, int64_t step_ns) {
  for (int i = 0; i < kNumJoints; ++i) {
    EmulatedAxis& axis = axes_[static_cast<size_t>(i)];
    axis.torque_estimate_Nm = can::motorTorque(axis.mapping, applied_Nm[i]);
  }
  if (torques_period_ns_ <= 0) return;
  torques_elapsed_ns_ += step_ns;
  if (torques_elapsed_ns_ < torques_period_ns_) return;
  torques_elapsed_ns_ %= torques_period_ns_;  // once a step at most, a period shorter than a step too
  for (const EmulatedAxis& axis : axes_) {
    if (!axis.silent) sendTorques(axis);
  }
}

void OdriveEmulator::sendHeartbeats() {
  for (const EmulatedAxis& axis : axes_) {
    if (axis.silent) continue;
    send(odrive::encodeHeartbeat(axis.mapping.node_id, {axis.errors, axis.state, 0, false}));
  }
}

}  // namespace arm
