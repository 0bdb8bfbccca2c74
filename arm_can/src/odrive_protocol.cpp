// MotorProtocol for ODrive CAN Simple, on top of the pure codec.
#include "arm_can/motor_protocol.hpp"
#include "arm_can/odrive_cansimple.hpp"

namespace arm::can {
namespace {

class OdriveProtocol final : public MotorProtocol {
 public:
  const char* name() const override { return "odrive"; }
  FeedbackMode feedbackMode() const override { return FeedbackMode::Streamed; }

  std::vector<CanFilter> filters(uint8_t node_id) const override {
    return {{odrive::frameId(node_id, static_cast<odrive::Cmd>(0)), 0x7E0}};  // every command of the node
  }

  int armFrames(uint8_t node_id, CanFrame* out) const override {
    out[0] = odrive::encodeSetControllerMode(node_id, odrive::ControlMode::TorqueControl,
                                             odrive::InputMode::Passthrough);
    out[1] = odrive::encodeSetInputTorque(node_id, 0.0f);
    out[2] = odrive::encodeSetAxisState(node_id, odrive::AxisState::ClosedLoopControl);
    return 3;
  }

  int disarmFrames(uint8_t node_id, CanFrame* out) const override {
    out[0] = odrive::encodeSetInputTorque(node_id, 0.0f);
    out[1] = odrive::encodeSetAxisState(node_id, odrive::AxisState::Idle);
    return 2;
  }

  int clearErrorsFrames(uint8_t node_id, CanFrame* out) const override {
    out[0] = odrive::encodeClearErrors(node_id);
    return 1;
  }

  int commandFrames(uint8_t node_id, const MotorCommand& command, CanFrame* out, const char*& refusal) const override {
    if (command.hasImpedance()) {
      refusal = "drive-side impedance over ODrive CAN Simple is not implemented in this bridge: it sends torque only";
      return 0;
    }
    out[0] = odrive::encodeSetInputTorque(node_id, static_cast<float>(command.torque_Nm));
    return 1;
  }

  DecodeResult decode(const CanFrame& frame, DriveFeedback& feedback) const override {
    if (frame.error) return DecodeResult::NotOurs;
    feedback.node_id = odrive::nodeOf(frame.id);
    switch (static_cast<odrive::Cmd>(odrive::cmdOf(frame.id))) {
      case odrive::Cmd::Heartbeat: {
        if (frame.rtr) return DecodeResult::NotOurs;  // a query, not an answer
        const auto heartbeat = odrive::decodeHeartbeat(frame);
        if (!heartbeat) return DecodeResult::Malformed;
        feedback.kind = DriveFeedback::Kind::Status;
        feedback.closed_loop = heartbeat->axis_state == odrive::AxisState::ClosedLoopControl;
        feedback.errors = heartbeat->axis_error;
        feedback.state_name = odrive::toString(heartbeat->axis_state);
        return DecodeResult::Feedback;
      }
      case odrive::Cmd::GetEncoderEstimates: {
        if (frame.rtr) return DecodeResult::NotOurs;
        const auto estimates = odrive::decodeEncoderEstimates(frame);
        if (!estimates) return DecodeResult::Malformed;
        feedback.kind = DriveFeedback::Kind::Motion;
        feedback.position_turns = estimates->position_turns;
        feedback.velocity_turns_s = estimates->velocity_turns_s;
        return DecodeResult::Feedback;
      }
      case odrive::Cmd::GetError: {
        if (frame.rtr) return DecodeResult::NotOurs;
        const auto status = odrive::decodeErrorStatus(frame);
        if (!status) return DecodeResult::Malformed;
        feedback.kind = DriveFeedback::Kind::Errors;
        feedback.errors = status->active_errors | status->disarm_reason;
        return DecodeResult::Feedback;
      }
      default:
        return DecodeResult::NotOurs;  // host commands, ours or another host's
    }
  }

  std::string describeErrors(uint32_t errors) const override { return odrive::describeErrors(errors); }
};

}  // namespace

std::unique_ptr<MotorProtocol> makeOdriveProtocol() { return std::make_unique<OdriveProtocol>(); }

}  // namespace arm::can
