// MotorProtocol for ODrive CAN Simple, on top of the pure codec. Pure torque goes in torque control
// (Set_Input_Torque); a command with drive-side impedance switches the axis to position control, whose cascade
//   torque = vel_gain (pos_gain (input_pos - pos) + vel_ff - vel) + torque_ff
// is the impedance law with damping vel_gain and stiffness pos_gain vel_gain (the velocity integrator off).
#include <array>
#include <cmath>

#include "arm_can/motor_protocol.hpp"
#include "arm_can/odrive_cansimple.hpp"

namespace arm::can {
namespace {

// A gain changes the drive's only when it moved this much: the model's inertia, and with it the gains, changes
// a little every tick, and a gain frame each tick would double the bus load.
constexpr double kGainDeadband = 0.02;

bool differs(float sent, double wanted) {
  return std::abs(wanted - sent) > kGainDeadband * std::max(std::abs(wanted), std::abs(static_cast<double>(sent)));
}

class OdriveProtocol final : public MotorProtocol {
 public:
  const char* name() const override { return "odrive"; }
  FeedbackMode feedbackMode() const override { return FeedbackMode::Streamed; }

  std::vector<CanFilter> filters(uint8_t node_id) const override {
    return {{odrive::frameId(node_id, static_cast<odrive::Cmd>(0)), 0x7E0},  // every command of the node
            {static_cast<uint32_t>(odrive::Cmd::Heartbeat), 0x01F}};           // every node's heartbeat (scan)
  }

  int probeFrames(uint8_t, CanFrame*) const override { return 0; }  // heartbeats come at 10 Hz on their own
  int readErrorsFrames(uint8_t node_id, CanFrame* out) const override {
    out[0] = odrive::encodeGetErrorRequest(node_id);
    return 1;
  }
  int calibrationFrames(uint8_t node_id, CanFrame* out) const override {
    out[0] = odrive::encodeSetAxisState(node_id, odrive::AxisState::FullCalibrationSequence);
    return 1;
  }
  int setZeroFrames(uint8_t, CanFrame*) const override { return 0; }  // an encoder offset is ODrive's own config

  int armFrames(uint8_t node_id, CanFrame* out) override {
    out[0] = odrive::encodeSetControllerMode(node_id, odrive::ControlMode::TorqueControl,
                                             odrive::InputMode::Passthrough);
    out[1] = odrive::encodeSetInputTorque(node_id, 0.0f);
    out[2] = odrive::encodeSetAxisState(node_id, odrive::AxisState::ClosedLoopControl);
    drive(node_id) = Drive{};  // in torque control, gains unknown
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

  const char* fitToRange(uint8_t, MotorCommand& c) const override {
    if (!c.hasImpedance() || std::abs(c.torque_Nm) <= odrive::kMaxFeedForward) return nullptr;
    c.torque_Nm = std::copysign(odrive::kMaxFeedForward, c.torque_Nm);
    return "a torque feed-forward beyond Set_Input_Pos's int16 thousandths (+-32.767)";
  }

  const char* cannotExpress(uint8_t, const MotorCommand& c) const override {
    if (!c.hasImpedance()) return nullptr;
    if (c.stiffness_Nm_turn > 0.0 && c.damping_Nm_s_turn <= 0.0) {
      return "ODrive's position loop runs through its velocity loop: a stiffness needs a damping (vel_gain) too";
    }
    if (std::abs(c.velocity_turns_s) > odrive::kMaxFeedForward) {  // the torque's saturates (fitToRange)
      return "Set_Input_Pos carries its velocity feed-forward as int16 thousandths: +-32.767 turn/s at most";
    }
    return nullptr;
  }

  int commandFrames(uint8_t node_id, const MotorCommand& c, CanFrame* out) override {
    Drive& d = drive(node_id);
    int n = 0;
    const bool unknown = !d.known;
    d.known = true;
    if (!c.hasImpedance()) {
      if (d.position_control || unknown) {
        out[n++] = odrive::encodeSetControllerMode(node_id, odrive::ControlMode::TorqueControl,
                                                   odrive::InputMode::Passthrough);
        d.position_control = false;
      }
      out[n++] = odrive::encodeSetInputTorque(node_id, static_cast<float>(c.torque_Nm));
      return n;
    }
    const double vel_gain = c.damping_Nm_s_turn;
    const double pos_gain = vel_gain > 0.0 ? c.stiffness_Nm_turn / vel_gain : 0.0;
    // The input first, then the mode: the axis must not enter position control towards an old input_pos.
    odrive::InputPos input{static_cast<float>(c.position_turns), static_cast<float>(c.velocity_turns_s),
                           static_cast<float>(c.torque_Nm)};
    if (unknown) d.position_control = false;  // say the mode and both gains again
    if (!d.position_control || differs(d.vel_gain, vel_gain)) {
      out[n++] = odrive::encodeSetVelGains(node_id, {static_cast<float>(vel_gain), 0.0f});
      d.vel_gain = static_cast<float>(vel_gain);
    }
    if (!d.position_control || differs(d.pos_gain, pos_gain)) {
      out[n++] = odrive::encodeSetPosGain(node_id, static_cast<float>(pos_gain));
      d.pos_gain = static_cast<float>(pos_gain);
    }
    out[n++] = odrive::encodeSetInputPos(node_id, input);
    if (!d.position_control) {
      out[n++] = odrive::encodeSetControllerMode(node_id, odrive::ControlMode::PositionControl,
                                                 odrive::InputMode::Passthrough);
      d.position_control = true;
    }
    return n;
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
      case odrive::Cmd::GetTorques: {
        if (frame.rtr) return DecodeResult::NotOurs;  // a request, ours or another host's
        const auto torques = odrive::decodeTorques(frame);
        if (!torques) return DecodeResult::Malformed;
        feedback.kind = DriveFeedback::Kind::Torque;
        feedback.torque_Nm = torques->torque_estimate_Nm;
        feedback.torque_target_Nm = torques->torque_target_Nm;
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

  void frameLost(uint8_t node_id) override { drive(node_id).known = false; }

 private:
  // What each drive was last told, by node id.
  struct Drive {
    bool known = true;  // false after a frame to it was lost
    bool position_control = false;
    float pos_gain = 0.0f;
    float vel_gain = 0.0f;
  };
  Drive& drive(uint8_t node_id) { return drives_[node_id & odrive::kMaxNodeId]; }

  std::array<Drive, odrive::kMaxNodeId + 1> drives_{};
};

}  // namespace

std::unique_ptr<MotorProtocol> makeOdriveProtocol() { return std::make_unique<OdriveProtocol>(); }

}  // namespace arm::can
