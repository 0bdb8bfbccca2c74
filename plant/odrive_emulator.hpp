#pragma once
// The plant's motor drivers as ODrive axes on CAN (arm-plant --can): each axis keeps ODrive's state
// machine (nothing acts unless the axis is in closed-loop control), answers the frames the bridge sends, and
// disarms with WATCHDOG_TIMER_EXPIRED when the host goes silent. In torque control it applies Set_Input_Torque; in
// position control its cascade vel_gain (pos_gain (input_pos - pos) + vel_ff - vel) + torque_ff, closed by the
// plant at its substeps (the gains start at 0 here, where a real ODrive has its configured ones). Every axis, armed or
// not, sends Get_Torques at plant.can.torques_msg_rate_ms of the plant's ticks (and on request): the torque the arm
// got over the tick, and the input torque of its mode. An axis in closed loop faster than vel_limit_tolerance times its
// vel_limit disarms with VELOCITY_LIMIT_VIOLATION, checked on the measured state after each step (a real ODrive
// checks its own estimate at 8 kHz); the torque-mode clamp (enable_torque_mode_vel_limit) is off, as
// docs/can-bridge.md sets the drives.
#include <array>
#include <cstdint>

#include "arm_can/can_bus.hpp"
#include "arm_can/joint_mapping.hpp"
#include "arm_can/odrive_cansimple.hpp"
#include "arm_config/config.hpp"
#include "arm_math/dynamics_model.hpp"
#include "emulated_drives.hpp"

namespace arm {

struct EmulatedAxis {
  can::AxisMapping mapping;
  can::odrive::AxisState state = can::odrive::AxisState::Idle;
  can::odrive::ControlMode control_mode = can::odrive::ControlMode::PositionControl;  // ODrive's default
  uint32_t errors = 0;
  uint32_t disarm_reason = 0;
  double input_torque_Nm = 0.0;  // motor side
  can::odrive::InputPos input_pos;  // position control's input, motor side
  double pos_gain = 0.0;            // (rev/s) / rev
  double vel_gain = 0.0;            // N m / (rev/s)
  int64_t last_rx_ns = -1;       // the watchdog is fed by every frame addressed to the axis
  int64_t calibrated_at_ns = -1;  // a full calibration sequence in progress ends then
  bool silent = false;           // test aid: the driver stops sending and listening
  bool torque_since_estimate = false;  // lockstep: a torque arrived since the last encoder estimate
  double torque_estimate_Nm = 0.0;  // motor side: what the arm got over the plant's last step (Get_Torques)
  double overspeed_turns_s = 0.0;   // vel_limit x vel_limit_tolerance at the motor; 0: no overspeed error
};

class OdriveEmulator final : public EmulatedDrives {
 public:
  static constexpr int64_t kCalibration_ns = 2'000'000'000;  // a real one takes 10-20 s; the emulator's is shorter
  // The drives' own settings ([plant.can]), the joints' mapping to motors ([can]), and the joints' speed limits
  // (arm.joint_velocity_limit_rad_s) their vel_limit follows.
  OdriveEmulator(const DriveEmulatorConfig& drives, const CanConfig& can_config, can::CanBus& can,
                 const JointVector& joint_velocity_limit_rad_s);

  // Handles one frame from the bus.
  const char* protocolName() const override { return "ODrive"; }
  void onFrame(const can::CanFrame& frame, int64_t now_ns) override;
  // Runs the watchdogs; returns the joint torques the axes apply now (the feed-forward, in position control).
  JointVector update(int64_t now_ns) { return actuation(now_ns).torque_Nm; }
  ActuatorCommand actuation(int64_t now_ns) override;
  void sendEncoderEstimates(const JointState& state);
  void sendStreamedFeedback(const JointState& measured) override { sendEncoderEstimates(measured); }
  void sendHeartbeats() override;
  void sendTorqueReports(const JointVector& applied_Nm, int64_t step_ns) override;
  void sendAnswers(const JointState&) override {}
  void silence(int joint) override { axes_[static_cast<size_t>(joint)].silent = true; }
  bool silent(int joint) const override { return axis(joint).silent; }
  int nodeId(int joint) const override { return axis(joint).mapping.node_id; }
  int describeAxis(int joint, char* out, size_t room) const override;
  bool commandRoundComplete() const override { return torqueRoundComplete(); }
  bool stepsOnRounds() const override { return armedAxes() > 0; }
  void stepped(const JointState& measured) override;
  // Lockstep: every axis in closed loop has received a torque since the last encoder estimates, the
  // newest of them for the last such axis (the bridge sends a round in joint order, so a stray frame
  // cannot shift the rounds), and at least one axis is in closed loop.
  bool torqueRoundComplete() const;
  int armedAxes() const override;

  const EmulatedAxis& axis(int joint) const { return axes_[static_cast<size_t>(joint)]; }
  int64_t framesSent() const override { return frames_sent_; }
  int64_t framesReceived() const override { return frames_received_; }
  int64_t sendFailures() const override { return send_failures_; }

 private:
  void send(const can::CanFrame& frame);
  void sendTorques(const EmulatedAxis& axis);
  void disarm(EmulatedAxis& axis, uint32_t reason);

  can::CanBus& can_;
  int64_t watchdog_ns_;
  int64_t torques_period_ns_;      // 0: no cyclic Get_Torques
  int64_t torques_elapsed_ns_ = 0;  // of the plant's steps since the last
  std::array<EmulatedAxis, kNumJoints> axes_;
  int64_t frames_sent_ = 0;
  int64_t frames_received_ = 0;
  int64_t send_failures_ = 0;
  int last_torque_axis_ = -1;  // joint index of the newest Set_Input_Torque
};

}  // namespace arm
