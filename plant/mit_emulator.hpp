#pragma once
// The plant's motor drivers as MIT-mode drives (CubeMars AK series) on CAN: arm-plant --can with
// can.protocol = "mit". Like the real ones, each answers every frame addressed to it and sends nothing else; it
// applies its impedance law tau = kp (p - theta) + kd (v - omega) + t only in motor mode, at the plant's integrator
// substeps; it keeps its last command across leaving and entering motor mode (so entering without a zero command
// first kicks the arm); its answers wrap at the range ends; and an optional CAN timeout zeroes its command.
#include <array>
#include <cstdint>

#include "arm_can/can_bus.hpp"
#include "arm_can/joint_mapping.hpp"
#include "arm_can/mit_mode.hpp"
#include "arm_config/config.hpp"
#include "emulated_drives.hpp"

namespace arm {

struct MitAxis {
  can::AxisMapping mapping;
  can::mit::Ranges ranges;
  bool motor_mode = false;
  can::mit::Command command;        // the last one received, in the drive's units (rad of its output)
  double zero_offset_rad = 0.0;     // set by the set-zero frame: where the drive's position reads 0
  int64_t last_command_ns = -1;     // the newest non-special frame: what feeds the CAN timeout
  int64_t paused_until_ns = -1;     // after set zero, the drive does not listen for a while
  bool answer_due = false;
  bool zero_due = false;            // set zero: taken at the next answer, from the position then
  bool command_since_step = false;  // lockstep: a frame came since the last step
  bool silent = false;              // test aid: the drive stops answering and listening
  uint8_t error_code = 0;           // test aid: what its replies report in their error byte (DLC 8)
  int64_t commands_received = 0;
  int64_t mode_entries = 0;
};

class MitEmulator final : public EmulatedDrives {
 public:
  static constexpr int64_t kSetZeroPause_ns = 1'000'000'000;  // CubeMars units stop answering for about a second

  // `torque_limit_Nm` is what the simulated actuators give at most (joint side): a reply reports the torque applied.
  MitEmulator(const DriveEmulatorConfig& drives, const CanConfig& can_config, can::CanBus& can,
              const JointVector& torque_limit_Nm = JointVector::Constant(1e9));

  const char* protocolName() const override { return "MIT-mode"; }
  void onFrame(const can::CanFrame& frame, int64_t now_ns) override;
  ActuatorCommand actuation(int64_t now_ns) override;
  void sendStreamedFeedback(const JointState&) override {}
  void sendTorqueReports(const JointVector&, int64_t) override {}
  void sendHeartbeats() override {}
  void sendAnswers(const JointState& measured) override;
  bool commandRoundComplete() const override;
  bool stepsOnRounds() const override { return true; }
  void stepped(const JointState& measured) override;
  int armedAxes() const override;

  void silence(int joint) override { axes_[static_cast<size_t>(joint)].silent = true; }
  void reportError(int joint, uint8_t code) { axes_[static_cast<size_t>(joint)].error_code = code; }  // test aid
  bool silent(int joint) const override { return axis(joint).silent; }
  int nodeId(int joint) const override { return axis(joint).mapping.node_id; }
  int describeAxis(int joint, char* out, size_t room) const override;
  const MitAxis& axis(int joint) const { return axes_[static_cast<size_t>(joint)]; }

  int64_t framesSent() const override { return frames_sent_; }
  int64_t framesReceived() const override { return frames_received_; }
  int64_t sendFailures() const override { return send_failures_; }

 private:
  can::CanBus& can_;
  int64_t timeout_ns_;  // 0: no CAN timeout
  uint32_t reply_id_master_;
  bool reply_on_master_;
  uint8_t reply_dlc_;
  JointVector torque_limit_Nm_;
  std::array<MitAxis, kNumJoints> axes_;
  int64_t frames_sent_ = 0;
  int64_t frames_received_ = 0;
  int64_t send_failures_ = 0;
};

}  // namespace arm
