#include "mit_emulator.hpp"

#include <algorithm>
#include <cstdio>

#include "arm_loop/clock.hpp"

namespace arm {

namespace mit = can::mit;

MitEmulator::MitEmulator(const DriveEmulatorConfig& drives, const CanConfig& can_config, can::CanBus& can,
                         const JointVector& torque_limit_Nm)
    : can_(can),
      timeout_ns_(msToNs(drives.mit_timeout_ms)),
      reply_id_master_(static_cast<uint32_t>(can_config.mit.master_id)),
      reply_on_master_(can_config.mit.reply_on_master),
      reply_dlc_(static_cast<uint8_t>(drives.mit_reply_dlc)),
      torque_limit_Nm_(torque_limit_Nm) {
  for (int i = 0; i < kNumJoints; ++i) {
    MitAxis& a = axes_[static_cast<size_t>(i)];
    a.mapping = can::axisMapping(can_config, i);
    const MitConfig& m = can_config.mit;
    a.ranges = {m.position_rad[i], m.velocity_rad_s[i], m.torque_Nm[i], m.kp_max[i], m.kd_max[i]};
  }
}

void MitEmulator::onFrame(const can::CanFrame& frame, int64_t now_ns) {
  if (frame.error || frame.rtr) return;
  MitAxis* axis = nullptr;
  for (MitAxis& a : axes_) {
    if (a.mapping.node_id == frame.id && !a.silent) axis = &a;
  }
  if (axis == nullptr || frame.len != 8) return;  // the firmware reads only 8-byte frames of its own id
  if (axis->paused_until_ns > now_ns) return;
  ++frames_received_;
  if (mit::isSpecialFrame(frame)) {
    switch (frame.data[7]) {
      case 0xFC:
        if (!axis->motor_mode) ++axis->mode_entries;
        axis->motor_mode = true;  // the last command stays: the drive applies it at once
        break;
      case 0xFD: axis->motor_mode = false; break;
      default:  // 0xFE, set zero: taken from the position at the answer, then a pause
        axis->zero_due = true;
        axis->paused_until_ns = now_ns + kSetZeroPause_ns;
        break;
    }
  } else if (const auto command = mit::decodeCommand(frame, axis->ranges)) {
    axis->command = *command;  // unpacked in either mode, as CubeMars firmware does: a zero command before
                               // entering motor mode is what keeps the arm from a kick
    axis->last_command_ns = now_ns;
    ++axis->commands_received;
  }
  axis->answer_due = true;
  axis->command_since_step = true;
}

ActuatorCommand MitEmulator::actuation(int64_t now_ns) {
  ActuatorCommand out;
  for (int i = 0; i < kNumJoints; ++i) {
    MitAxis& a = axes_[static_cast<size_t>(i)];
    if (timeout_ns_ > 0 && a.last_command_ns >= 0 && now_ns - a.last_command_ns > timeout_ns_) {
      a.command.kp = a.command.kd = a.command.torque_Nm = 0.0;  // the newer firmware's CAN timeout
    }
    if (!a.motor_mode || a.silent) continue;
    // The drive's law in its own units, seen from the joint (joint_mapping.hpp): the angle offsets cancel in
    // p - theta except for the drive's own zero.
    const mit::Command& c = a.command;
    out.torque_Nm[i] = can::jointTorque(a.mapping, c.torque_Nm);
    out.position_ref_rad[i] = can::jointAngle(a.mapping, (c.position_rad + a.zero_offset_rad) / can::kRadPerTurn);
    out.velocity_ref_rad_s[i] = can::jointVelocity(a.mapping, c.velocity_rad_s / can::kRadPerTurn);
    out.stiffness_Nm_rad[i] = can::jointGain(a.mapping, c.kp * can::kRadPerTurn);
    out.damping_Nm_s_rad[i] = can::jointGain(a.mapping, c.kd * can::kRadPerTurn);
  }
  return out;
}

void MitEmulator::sendAnswers(const JointState& measured) {
  for (int i = 0; i < kNumJoints; ++i) {
    MitAxis& a = axes_[static_cast<size_t>(i)];
    if (!a.answer_due || a.silent) continue;
    a.answer_due = false;
    const double theta = can::motorTurns(a.mapping, measured.position_rad[i]) * can::kRadPerTurn;
    if (a.zero_due) {
      a.zero_due = false;
      a.zero_offset_rad = theta;
    }
    mit::Reply reply;
    reply.driver_id = a.mapping.node_id;
    reply.position_rad = theta - a.zero_offset_rad;  // not clamped: beyond the range it wraps
    reply.velocity_rad_s = can::motorVelocity(a.mapping, measured.velocity_rad_s[i]) * can::kRadPerTurn;
    if (a.motor_mode) {
      const mit::Command& c = a.command;
      const double tau = c.kp * (c.position_rad - reply.position_rad) + c.kd * (c.velocity_rad_s - reply.velocity_rad_s) +
                         c.torque_Nm;
      const double limit = std::min(a.ranges.torque_Nm, std::abs(can::motorTorque(a.mapping, torque_limit_Nm_[i])));
      reply.torque_Nm = std::clamp(tau, -limit, limit);
    }
    reply.temperature_raw = 25;
    reply.error_code = a.error_code;
    const uint32_t id = reply_on_master_ ? reply_id_master_ : a.mapping.node_id;
    if (can_.send(mit::encodeReply(id, reply, a.ranges, reply_dlc_))) {
      ++frames_sent_;
    } else {
      ++send_failures_;
    }
  }
}

bool MitEmulator::commandRoundComplete() const {
  bool any = false;
  for (const MitAxis& a : axes_) {
    if (a.silent) continue;
    if (!a.command_since_step) return false;
    any = true;
  }
  return any;
}

void MitEmulator::stepped(const JointState&) {
  for (MitAxis& a : axes_) a.command_since_step = false;
}

int MitEmulator::armedAxes() const {
  int armed = 0;
  for (const MitAxis& a : axes_) armed += a.motor_mode && !a.silent ? 1 : 0;
  return armed;
}

int MitEmulator::describeAxis(int joint, char* out, size_t room) const {
  const MitAxis& a = axis(joint);
  return std::snprintf(out, room, "motor %d %s%s", a.mapping.node_id, a.motor_mode ? "MOTOR_MODE" : "REST",
                       a.silent ? " SILENT" : "");
}

}  // namespace arm
