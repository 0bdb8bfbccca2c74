#pragma once
// What the bridge knows of each motor driver, from its feedback frames, and the checks on it: an axis error,
// a driver gone silent (no heartbeat, no encoder estimate; for a drive that only answers, no answer), an axis
// that left closed-loop control, and whether every axis has armed. A drive that only answers (MIT) reports no
// state: it is in motor mode once it answers after the bridge told it to enter. Pure: the caller passes the time
// in and acts on the verdicts.
#include <array>
#include <optional>
#include <string>

#include "arm_can/joint_mapping.hpp"
#include "arm_can/motor_protocol.hpp"
#include "arm_config/config.hpp"
#include "arm_loop/deadline.hpp"
#include "arm_math/types.hpp"
#include "bridge_fault.hpp"

namespace arm {

struct AxisStatus {
  can::AxisMapping mapping;
  // Armed by each heartbeat (from a drive that only answers: each answer) and each encoder estimate; their
  // timeouts, bridge.heartbeat_timeout_ms and bridge.encoder_timeout_ms, are set by AxisSupervisor.
  Deadline heartbeat{0};
  Deadline encoder{0};
  int64_t last_feedback_ns = -1;  // any frame from the drive
  bool closed_loop = false;
  uint32_t errors = 0;
  std::string error_text = "none";  // the protocol's words for `errors`, made when they change, not per status
  uint32_t previous_errors = 0;      // the word before, and its words: a word that alternates allocates nothing
  std::string previous_error_text = "none";
  const char* state_name = "UNKNOWN";
  double position_turns = 0.0;
  double velocity_turns_s = 0.0;
  double commanded_torque_Nm = 0.0;  // joint side, last sent
  bool has_measured_torque = false;  // the drive reports its torque (MIT)...
  double measured_torque_Nm = 0.0;   // ...motor side
  bool motor_mode_requested = false; // a drive that only answers: told to enter motor mode, not to leave it
  bool new_motion = false;           // an estimate arrived since the last ARM_STATE
};

class AxisSupervisor {
 public:
  AxisSupervisor(const BridgeConfig& bridge, const CanConfig& can_config, const can::MotorProtocol& protocol);

  // The axis driven by this node, or nullptr when it is none of ours.
  const AxisStatus* find(uint8_t node_id) const;
  int jointOf(uint8_t node_id) const;  // its joint index, or -1
  // Feedback decoded from a driver. Returns false when it is from no axis of ours.
  bool onFeedback(const can::DriveFeedback& feedback, int64_t now_ns);
  // Arming starts over: only a heartbeat after this counts as closed loop.
  void restartArming();
  void clearErrors();
  // What the bridge sent an axis: for a drive that only answers, its mode follows from these.
  void armFramesSent(int i);
  void disarmFramesSent(int i);
  bool answersOnly() const { return mode_ == can::FeedbackMode::Answers; }

  // Why the axes are not fit to be driven (FaultCode::None when they are). An armed bridge also needs fresh
  // feedback and closed-loop control on every axis; an arming one only the absence of errors.
  Fault fault(bool armed, int64_t now_ns) const;
  bool allArmed(int64_t now_ns) const;
  // Arming did not complete within timeout_ms: which axes keep it from completing.
  Fault armingTimeout(int64_t timeout_ms, int64_t now_ns) const;
  const can::MotorProtocol& protocol() const { return protocol_; }
  // True once per round: every axis has sent an estimate since the last call that returned true.
  bool takeMotionRound();

  JointVector positions_rad() const;
  JointVector velocities_rad_s() const;
  // Joint side: what the drive reports it gives, or else what was last commanded.
  double jointTorque(int i) const;
  AxisStatus& axis(int i) { return axes_[static_cast<size_t>(i)]; }
  const AxisStatus& axis(int i) const { return axes_[static_cast<size_t>(i)]; }
  std::string name(int i) const;

 private:
  static bool fresh(const Deadline& sign_of_life, int64_t now_ns) {
    return sign_of_life.armed() && !sign_of_life.expired(now_ns);  // never heard counts as stale
  }
  bool feedbackFresh(const AxisStatus& axis, int64_t now_ns) const;
  void setErrors(AxisStatus& axis, uint32_t errors);

  const can::MotorProtocol& protocol_;
  can::FeedbackMode mode_;
  std::array<AxisStatus, kNumJoints> axes_;
};

}  // namespace arm
