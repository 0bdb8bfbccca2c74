// MotorProtocol for MIT mode, on top of the pure codec (mit_mode.hpp). A drive answers every frame it is sent
// and sends nothing else, so it has no heartbeat and no state of its own to report: the bridge polls every axis
// every tick, and knows whether an axis is in motor mode from what it sent.
#include <cmath>

#include "arm_can/mit_protocol.hpp"

#include "arm_can/joint_mapping.hpp"

namespace arm::can {
namespace {

// The error codes of newer CubeMars firmware (DLC 8 replies), as TMotorCANControl lists them.
const char* errorName(uint32_t code) {
  switch (code) {
    case 0: return "none";
    case 1: return "OVER_TEMPERATURE";
    case 2: return "OVER_CURRENT";
    case 3: return "OVER_VOLTAGE";
    case 4: return "UNDER_VOLTAGE";
    case 5: return "ENCODER_FAULT";
    case 6: return "PHASE_CURRENT_UNBALANCE";
    default: return nullptr;
  }
}

// Half of one code's width for a field spanning +-range in `bits` bits.
double halfStep(double range, int bits) { return range / static_cast<double>((1u << bits) - 1u); }

class MitProtocol final : public MotorProtocol {
 public:
  explicit MitProtocol(const MitBus& bus) : bus_(bus) {}

  const char* name() const override { return "mit"; }
  FeedbackMode feedbackMode() const override { return FeedbackMode::Answers; }

  std::vector<CanFilter> filters(uint8_t node_id) const override {
    return {{bus_.reply_on_master ? bus_.master_id : uint32_t{node_id}, 0x7FF}};
  }

  // A drive remembers its last command: a zero command first, so that entering motor mode gives no kick where the
  // firmware unpacks commands at rest (CubeMars), and one after, where it unpacks them only in motor mode (Katz).
  int armFrames(uint8_t node_id, CanFrame* out) override {
    out[0] = mit::zeroCommand(node_id, rangesOf(node_id));
    out[1] = mit::enterMotorMode(node_id);
    out[2] = mit::zeroCommand(node_id, rangesOf(node_id));
    return 3;
  }

  int disarmFrames(uint8_t node_id, CanFrame* out) const override {
    out[0] = mit::zeroCommand(node_id, rangesOf(node_id));
    out[1] = mit::exitMotorMode(node_id);
    return 2;
  }

  int clearErrorsFrames(uint8_t, CanFrame*) const override { return 0; }  // MIT mode has no such command

  // A zero command: harmless in either mode, and every drive answers it.
  int probeFrames(uint8_t node_id, CanFrame* out) const override {
    out[0] = mit::zeroCommand(node_id, rangesOf(node_id));
    return 1;
  }
  int readErrorsFrames(uint8_t node_id, CanFrame* out) const override { return probeFrames(node_id, out); }
  int calibrationFrames(uint8_t, CanFrame*) const override { return 0; }  // done in the vendor's tool
  int setZeroFrames(uint8_t node_id, CanFrame* out) const override {
    out[0] = mit::setZero(node_id);
    return 1;
  }

  // A gain or torque beyond the drive's range saturates at it, said and counted (the encoder would clamp it silently);
  // a reference beyond its range is refused. The torque's own limit (can.torque_limit_Nm) is the gate's; here only
  // the drive's range counts.
  const char* fitToRange(uint8_t node_id, MotorCommand& c) const override {
    const mit::Ranges r = rangesOf(node_id);
    const char* cut = nullptr;
    if (c.stiffness_Nm_turn / kRadPerTurn > r.kp_max) {
      c.stiffness_Nm_turn = r.kp_max * kRadPerTurn;
      cut = "a stiffness beyond the MIT drive's kp range (can.mit: its model, or custom ranges)";
    }
    if (c.damping_Nm_s_turn / kRadPerTurn > r.kd_max) {
      c.damping_Nm_s_turn = r.kd_max * kRadPerTurn;
      cut = "a damping beyond the MIT drive's kd range (can.mit: its model, or custom ranges)";
    }
    if (std::abs(c.torque_Nm) > r.torque_Nm) {
      c.torque_Nm = std::copysign(r.torque_Nm, c.torque_Nm);
      cut = "a torque beyond the MIT drive's torque range (can.mit: its model; can.torque_limit_Nm above it)";
    }
    return cut;
  }

  const char* cannotExpress(uint8_t node_id, const MotorCommand& c) const override {
    // The gains and the torque saturate (fitToRange); a reference beyond its range would mean another place.
    const mit::Command d = toDrive(c);
    const mit::Ranges r = rangesOf(node_id);
    if (std::abs(d.position_rad) > r.position_rad) return "the reference is beyond the MIT drive's position range";
    if (std::abs(d.velocity_rad_s) > r.velocity_rad_s) return "the velocity reference is beyond the MIT drive's range";
    return nullptr;
  }

  int commandFrames(uint8_t node_id, const MotorCommand& c, CanFrame* out) override {
    out[0] = mit::encodeCommand(node_id, toDrive(c), rangesOf(node_id));
    return 1;
  }

  DecodeResult decode(const CanFrame& frame, DriveFeedback& feedback) const override {
    if (frame.error || frame.rtr || frame.len == 0 || mit::isSpecialFrame(frame)) return DecodeResult::NotOurs;
    if (bus_.reply_on_master ? frame.id != bus_.master_id : find(static_cast<uint8_t>(frame.id)) == nullptr) {
      return DecodeResult::NotOurs;
    }
    const uint8_t driver = frame.data[0];
    // On the motor's own id, byte 0 repeats it; a command from another host to that motor has no such rule,
    // and one whose first byte is the id cannot be told from a reply (a limit of that firmware's choice of id).
    if (!bus_.reply_on_master && frame.id != driver) return DecodeResult::NotOurs;
    feedback.node_id = driver;
    const mit::Ranges r = rangesOf(driver);  // a motor that is none of ours (a scan) reads on default ranges
    const auto reply = mit::decodeReply(frame, r);
    if (!reply) return DecodeResult::Malformed;
    // The drive's encoder truncates, so a code is the bottom of its bin: the middle is half a step up. Without it
    // a joint at rest reads -12 mrad/s on a +-50 rad/s range, never still.
    feedback.kind = DriveFeedback::Kind::Motion;
    feedback.position_turns = (reply->position_rad + halfStep(r.position_rad, 16)) / kRadPerTurn;
    feedback.velocity_turns_s = (reply->velocity_rad_s + halfStep(r.velocity_rad_s, 12)) / kRadPerTurn;
    feedback.has_torque = true;
    feedback.torque_Nm = reply->torque_Nm + halfStep(r.torque_Nm, 12);
    feedback.has_errors = reply->error_code.has_value();
    feedback.errors = reply->error_code.value_or(0);
    return DecodeResult::Feedback;
  }

  std::string describeErrors(uint32_t errors) const override {
    const char* known = errorName(errors);
    return known != nullptr ? known : "error code " + std::to_string(errors);
  }

 private:
  const MitBus::Motor* find(uint8_t id) const {
    for (const MitBus::Motor& m : bus_.motors) {
      if (m.id == id) return &m;
    }
    return nullptr;
  }
  // The drive works in radians of its output: turns of the mapping times 2 pi, gains per radian.
  static mit::Command toDrive(const MotorCommand& c) {
    mit::Command d;
    d.position_rad = c.position_turns * kRadPerTurn;
    d.velocity_rad_s = c.velocity_turns_s * kRadPerTurn;
    d.kp = c.stiffness_Nm_turn / kRadPerTurn;
    d.kd = c.damping_Nm_s_turn / kRadPerTurn;
    d.torque_Nm = c.torque_Nm;
    return d;
  }
  mit::Ranges rangesOf(uint8_t id) const {
    const MitBus::Motor* m = find(id);
    return m != nullptr ? m->ranges : mit::Ranges{};
  }

  MitBus bus_;
};

}  // namespace

std::unique_ptr<MotorProtocol> makeMitProtocol(const MitBus& bus) { return std::make_unique<MitProtocol>(bus); }

}  // namespace arm::can
