#include "axis_supervisor.hpp"

#include <utility>

#include "arm_loop/clock.hpp"

namespace arm {

AxisSupervisor::AxisSupervisor(const BridgeConfig& bridge, const CanConfig& can_config, const can::MotorProtocol& protocol)
    : protocol_(protocol),
      mode_(protocol.feedbackMode()) {
  for (int i = 0; i < kNumJoints; ++i) {
    AxisStatus& a = axis(i);
    a.mapping = can::axisMapping(can_config, i);
    a.heartbeat = Deadline(msToNs(bridge.heartbeat_timeout_ms));
    a.encoder = Deadline(msToNs(bridge.encoder_timeout_ms));
    a.error_text.reserve(256);
    a.previous_error_text.reserve(256);
  }
}

std::string AxisSupervisor::name(int i) const {
  return "node " + std::to_string(axis(i).mapping.node_id) + " (joint " + std::to_string(i + 1) + ")";
}

void AxisSupervisor::setErrors(AxisStatus& axis, uint32_t errors) {
  if (errors == axis.errors) return;
  std::swap(axis.errors, axis.previous_errors);
  std::swap(axis.error_text, axis.previous_error_text);
  if (errors == axis.errors) return;  // back to the word before: its text is kept
  axis.errors = errors;
  axis.error_text = protocol_.describeErrors(errors);
}

const AxisStatus* AxisSupervisor::find(uint8_t node_id) const {
  for (const AxisStatus& a : axes_) {
    if (a.mapping.node_id == node_id) return &a;
  }
  return nullptr;
}

int AxisSupervisor::jointOf(uint8_t node_id) const {
  const AxisStatus* axis = find(node_id);
  return axis == nullptr ? -1 : static_cast<int>(axis - axes_.data());
}

bool AxisSupervisor::onFeedback(const can::DriveFeedback& feedback, int64_t now_ns) {
  auto* axis = const_cast<AxisStatus*>(find(feedback.node_id));  // the one lookup; this member may change it
  if (axis == nullptr) return false;
  axis->last_feedback_ns = now_ns;
  switch (feedback.kind) {
    case can::DriveFeedback::Kind::Status:
      axis->heartbeat.arm(now_ns);
      axis->closed_loop = feedback.closed_loop;
      setErrors(*axis, feedback.errors);
      axis->state_name = feedback.state_name;
      break;
    case can::DriveFeedback::Kind::Motion:
      axis->encoder.arm(now_ns);
      axis->new_motion = true;
      axis->position_turns = feedback.position_turns;
      axis->velocity_turns_s = feedback.velocity_turns_s;
      axis->has_measured_torque = feedback.has_torque;
      axis->measured_torque_Nm = feedback.torque_Nm;
      if (feedback.has_errors) setErrors(*axis, feedback.errors);
      if (answersOnly()) {  // an answer is its only sign of life, and its mode is what it was told
        axis->heartbeat.arm(now_ns);
        axis->closed_loop = axis->motor_mode_requested;
        axis->state_name = axis->closed_loop ? "MOTOR_MODE" : "REST";
      }
      break;
    case can::DriveFeedback::Kind::Errors: setErrors(*axis, axis->errors | feedback.errors); break;
    case can::DriveFeedback::Kind::Torque:  // published as it comes (DriveTorqueSender); ARM_STATE keeps its torque
    case can::DriveFeedback::Kind::None: break;
  }
  return true;
}

void AxisSupervisor::restartArming() {
  for (AxisStatus& a : axes_) a.closed_loop = false;
}

void AxisSupervisor::armFramesSent(int i) { axis(i).motor_mode_requested = true; }

void AxisSupervisor::disarmFramesSent(int i) {
  AxisStatus& a = axis(i);
  a.motor_mode_requested = false;
  if (!answersOnly()) return;  // a streaming drive reports its own state
  a.closed_loop = false;
  if (a.encoder.armed()) a.state_name = "REST";
}

void AxisSupervisor::clearErrors() {
  for (AxisStatus& a : axes_) setErrors(a, 0);
}

bool AxisSupervisor::feedbackFresh(const AxisStatus& axis, int64_t now_ns) const {
  if (answersOnly()) return fresh(axis.encoder, now_ns);
  return fresh(axis.heartbeat, now_ns) && fresh(axis.encoder, now_ns);
}

Fault AxisSupervisor::fault(bool armed, int64_t now_ns) const {
  Fault f;
  for (int i = 0; i < kNumJoints; ++i) {
    const AxisStatus& a = axis(i);
    f.axis = i;
    if (a.errors != 0) {
      f.code = FaultCode::AxisError;
      f.errors = a.errors;
      return f;
    }
    if (!armed) continue;
    if (!feedbackFresh(a, now_ns) && answersOnly()) {
      f.code = FaultCode::AxisNoAnswer;
      f.value = a.encoder.timeoutNs() / 1'000'000;
      return f;
    }
    if (!feedbackFresh(a, now_ns)) {
      const bool no_heartbeat = !fresh(a.heartbeat, now_ns);
      f.code = no_heartbeat ? FaultCode::AxisNoHeartbeat : FaultCode::AxisNoEncoderEstimate;
      f.value = (no_heartbeat ? a.heartbeat : a.encoder).timeoutNs() / 1'000'000;
      return f;
    }
    if (!a.closed_loop) {
      f.code = FaultCode::AxisLeftClosedLoop;
      f.axis_state = a.state_name;
      return f;
    }
  }
  return Fault{};
}

bool AxisSupervisor::allArmed(int64_t now_ns) const {
  for (const AxisStatus& a : axes_) {
    if (!a.closed_loop || !feedbackFresh(a, now_ns)) return false;
  }
  return true;
}

Fault AxisSupervisor::armingTimeout(int64_t timeout_ms, int64_t now_ns) const {
  Fault f;
  f.code = FaultCode::ArmingTimeout;
  f.value = timeout_ms;
  for (int i = 0; i < kNumJoints; ++i) {
    const AxisStatus& a = axis(i);
    if (a.closed_loop && feedbackFresh(a, now_ns)) continue;
    f.not_armed[static_cast<size_t>(i)] = a.heartbeat.armed() ? a.state_name : "";
  }
  return f;
}

bool AxisSupervisor::takeMotionRound() {
  for (const AxisStatus& a : axes_) {
    if (!a.new_motion) return false;
  }
  for (AxisStatus& a : axes_) a.new_motion = false;
  return true;
}

JointVector AxisSupervisor::positions_rad() const {
  JointVector q;
  for (int i = 0; i < kNumJoints; ++i) q[i] = can::jointAngle(axis(i).mapping, axis(i).position_turns);
  return q;
}

double AxisSupervisor::jointTorque(int i) const {
  const AxisStatus& a = axis(i);
  return a.has_measured_torque ? can::jointTorque(a.mapping, a.measured_torque_Nm) : a.commanded_torque_Nm;
}

JointVector AxisSupervisor::velocities_rad_s() const {
  JointVector w;
  for (int i = 0; i < kNumJoints; ++i) w[i] = can::jointVelocity(axis(i).mapping, axis(i).velocity_turns_s);
  return w;
}

}  // namespace arm
