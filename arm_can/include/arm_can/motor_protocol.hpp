#pragma once
// What arm-bridge needs from a motor-driver protocol: ODrive CAN Simple and MIT mode implement it; a third
// protocol is a new implementation of this interface, not an edit of the bridge.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "arm_can/can_frame.hpp"
#include "arm_can/socketcan_bus.hpp"

namespace arm::can {

// One decoded frame from a driver.
struct DriveFeedback {
  enum class Kind { None, Status, Motion, Errors, Torque };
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
  // Torque: a report of the torque alone (ODrive's Get_Torques), motor side: torque_Nm is the drive's estimate of
  // what it gives, torque_target_Nm what it was told.
  double torque_target_Nm = 0.0;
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
  // Cuts a magnitude beyond the drive's own range to its bound (a torque, a stiffness, a damping: what saturates at
  // the drive, as a torque does at its limit), and says which (nullptr if none). Under gravity a hold with less
  // damping than asked for still holds, where a refused one would drop the arm.
  virtual const char* fitToRange(uint8_t node_id, MotorCommand& command) const {
    (void)node_id;
    (void)command;
    return nullptr;
  }
  // Why the protocol cannot carry this command (once fitted to the drive's range) to this node, or nullptr: such a
  // command is refused whole.
  virtual const char* cannotExpress(uint8_t node_id, const MotorCommand& command) const = 0;
  // The frames for one command it can carry (at most kMaxFramesPerStep; one, unless a mode or a gain changes:
  // a protocol may remember what each drive was last told).
  virtual int commandFrames(uint8_t node_id, const MotorCommand& command, CanFrame* out) = 0;
  // A frame to this node did not go out (the interface refused it): what the protocol remembers of the drive is
  // unknown, and the next command says it all again.
  virtual void frameLost(uint8_t node_id) { (void)node_id; }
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

std::unique_ptr<MotorProtocol> makeOdriveProtocol();  // MIT mode's: mit_protocol.hpp; from the config: make_motor_protocol.hpp

}  // namespace arm::can
