#pragma once
// What arm-bridge needs from a motor-driver protocol: ODrive CAN Simple and MIT mode implement it; a third
// protocol is a new implementation of this interface, not an edit of the bridge.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "arm_can/can_frame.hpp"
#include "arm_can/mit_mode.hpp"
#include "arm_can/socketcan_bus.hpp"

namespace arm::can {

// One decoded frame from a driver.
struct DriveFeedback {
  enum class Kind { None, Status, Motion, Errors };
  Kind kind = Kind::None;
  uint8_t node_id = 0;
  // Status: whether the axis is in closed-loop torque control, its error bits and state name.
  bool closed_loop = false;
  uint32_t errors = 0;
  const char* state_name = "";
  // Motion: motor side.
  double position_turns = 0.0;
  double velocity_turns_s = 0.0;
  bool has_torque = false;  // the drive reports the torque it gives (MIT)
  double torque_Nm = 0.0;
  bool has_errors = false;  // a motion frame that also carries the error state (MIT, DLC 8)
};

// The result of decoding a frame from the bus.
enum class DecodeResult { Feedback, NotOurs, Malformed };

// A command for one drive, motor side: a feed-forward torque, and the drive's own impedance around a reference
// (stiffness and damping zero: pure torque).
struct MotorCommand {
  double torque_Nm = 0.0;
  double position_turns = 0.0;
  double velocity_turns_s = 0.0;
  double stiffness_Nm_turn = 0.0;    // N m per turn of the motor
  double damping_Nm_s_turn = 0.0;    // N m per turn/s
  bool hasImpedance() const { return stiffness_Nm_turn != 0.0 || damping_Nm_s_turn != 0.0; }
};

// How a drive's feedback comes.
enum class FeedbackMode {
  Streamed,  // at the drive's own rate, with heartbeats that report its state (ODrive)
  Answers,   // one answer per frame it is sent, nothing else (MIT): the bridge polls every axis every tick
};

inline constexpr int kMaxFramesPerStep = 4;

class MotorProtocol {
 public:
  virtual ~MotorProtocol() = default;
  virtual const char* name() const = 0;
  virtual FeedbackMode feedbackMode() const = 0;
  // Receive filters that pass this node's frames.
  virtual std::vector<CanFilter> filters(uint8_t node_id) const = 0;
  // Each writes at most kMaxFramesPerStep frames into `out` and returns how many.
  // Frames that put an axis under torque control, without a kick from an old command.
  virtual int armFrames(uint8_t node_id, CanFrame* out) = 0;
  // Zero torque, then a safe, unpowered state.
  virtual int disarmFrames(uint8_t node_id, CanFrame* out) const = 0;
  virtual int clearErrorsFrames(uint8_t node_id, CanFrame* out) const = 0;
  // Why the protocol cannot carry this command, or nullptr: a command it cannot carry is refused whole.
  virtual const char* cannotExpress(const MotorCommand& command) const = 0;
  // The frames for one command it can carry (at most kMaxFramesPerStep; one, unless a mode or a gain changes:
  // a protocol may remember what each drive was last told).
  virtual int commandFrames(uint8_t node_id, const MotorCommand& command, CanFrame* out) = 0;
  // Bring-up, with the axes disarmed. Each returns 0 frames where the protocol has no such step.
  // A frame that makes a node answer, if it is there (scan); a drive that reports on its own needs none.
  virtual int probeFrames(uint8_t node_id, CanFrame* out) const = 0;
  // A request for the axis's errors (its answer decodes as Errors or as a Motion frame that carries them).
  virtual int readErrorsFrames(uint8_t node_id, CanFrame* out) const = 0;
  virtual int calibrationFrames(uint8_t node_id, CanFrame* out) const = 0;  // the drive's own calibration
  virtual int setZeroFrames(uint8_t node_id, CanFrame* out) const = 0;      // its zero at its present position
  // Decodes a frame from a driver. Host commands are NotOurs; a driver that is none of the bridge's axes decodes
  // too (a scan lists it), and the caller ignores it.
  virtual DecodeResult decode(const CanFrame& frame, DriveFeedback& feedback) const = 0;
  virtual std::string describeErrors(uint32_t errors) const = 0;
};

std::unique_ptr<MotorProtocol> makeOdriveProtocol();

// MIT mode: each motor's id and the ranges its firmware maps onto, and which id the replies come on.
struct MitBus {
  struct Motor {
    uint8_t id = 1;
    mit::Ranges ranges;
  };
  std::vector<Motor> motors;
  bool reply_on_master = true;  // on master_id (the Katz firmware), or on the motor's own id
  uint8_t master_id = 0;
};
std::unique_ptr<MotorProtocol> makeMitProtocol(const MitBus& bus);

// MIT mode's bus from the [can] section of the config (arm::CanConfig; a template so that this library does not
// depend on the config's).
template <class CanConfig>
MitBus mitBus(const CanConfig& can) {
  MitBus bus;
  for (size_t j = 0; j < can.node_ids.size(); ++j) {
    const auto i = static_cast<int>(j);
    const auto& m = can.mit;
    bus.motors.push_back({static_cast<uint8_t>(can.node_ids[j]),
                          {m.position_rad[i], m.velocity_rad_s[i], m.torque_Nm[i], m.kp_max[i], m.kd_max[i]}});
  }
  bus.reply_on_master = can.mit.reply_on_master;
  bus.master_id = static_cast<uint8_t>(can.mit.master_id);
  return bus;
}

// The protocol the config names (can.protocol, checked when the config was read).
template <class CanConfig>
std::unique_ptr<MotorProtocol> makeMotorProtocol(const CanConfig& can) {
  return can.protocol == "mit" ? makeMitProtocol(mitBus(can)) : makeOdriveProtocol();
}

}  // namespace arm::can
