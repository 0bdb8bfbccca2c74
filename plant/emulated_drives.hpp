#pragma once
// The plant's motor drivers on CAN (arm-plant --can), whichever protocol they speak: what CanPlantNode needs
// from them. OdriveEmulator streams its feedback; MitEmulator only answers the frames it is sent.
#include <cstdint>
#include <string>

#include "arm_can/can_frame.hpp"
#include "arm_math/actuator_command.hpp"
#include "arm_math/dynamics_model.hpp"

namespace arm {

class EmulatedDrives {
 public:
  virtual ~EmulatedDrives() = default;
  virtual const char* protocolName() const = 0;

  // Handles one frame from the bus.
  virtual void onFrame(const can::CanFrame& frame, int64_t now_ns) = 0;
  // Runs the drives' watchdogs; returns what the actuators apply now (torque, and the impedance a drive closes).
  virtual ActuatorCommand actuation(int64_t now_ns) = 0;
  // The feedback a drive sends of its own accord after a step (ODrive's encoder estimates; MIT: none).
  virtual void sendStreamedFeedback(const JointState& measured) = 0;
  virtual void sendHeartbeats() = 0;
  // The plant stepped step_ns under these joint torques (the state's torque, measuredTorque()): a drive that reports
  // its torque on its own (ODrive's Get_Torques, plant.can.torques_msg_rate_ms) does so when due, and answers a
  // request for it with them. MIT drives report theirs in every answer.
  virtual void sendTorqueReports(const JointVector& applied_Nm, int64_t step_ns) = 0;
  // The answers owed to the frames received since the last call (MIT; ODrive answers only its queries, at once).
  virtual void sendAnswers(const JointState& measured) = 0;
  // Lockstep: a full round of commands has come since the last step, so the plant may step once.
  virtual bool commandRoundComplete() const = 0;
  // Lockstep: whether the plant waits for rounds at all (MIT drives are polled every tick, even when resting).
  virtual bool stepsOnRounds() const = 0;
  // The plant stepped, to `measured`: a new round starts, and a drive watching its own speed sees it.
  virtual void stepped(const JointState& measured) = 0;
  virtual int armedAxes() const = 0;

  virtual void silence(int joint) = 0;
  virtual bool silent(int joint) const = 0;
  virtual int nodeId(int joint) const = 0;
  // One axis in words for the plant's status ("node 1 CLOSED_LOOP_CONTROL"), into a fixed buffer (no allocation).
  virtual int describeAxis(int joint, char* out, size_t room) const = 0;

  virtual int64_t framesSent() const = 0;
  virtual int64_t framesReceived() const = 0;
  virtual int64_t sendFailures() const = 0;
};

}  // namespace arm
