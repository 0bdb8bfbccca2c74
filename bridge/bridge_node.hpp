#pragma once
// arm-bridge: LCM on one side, motor drivers on CAN on the other. Publishes ARM_STATE once per round of
// feedback, turns each ARM_COMMAND that the command gate lets through into limited command frames (torque, and
// the drive-side impedance where the protocol carries it), and guards the path: stale commands (zero torque,
// then IDLE), silent or failing drivers (fault, the other axes to a safe state), error frames and bus-off.
// Recovery is explicit (ARM_BRIDGE_COMMAND).
// Drives that stream their feedback (ODrive) set the rate: a command goes out as soon as it arrives. Drives
// that only answer (MIT) are polled: every tick sends each axis the newest command (or a zero command), and the
// answers make the next state, so a command acts at the tick after the state it answers.
// Commands that answer states older than the controller was made for, in more than half of a window, put every drive
// into its own position hold (OwnHold), until they come on time for a window again.
// The node holds the command path and wires the rest: ArmingSupervisor (the state and its latched fault code),
// AxisSupervisor (each drive's feedback and checks), CanLink (the bus and its health), OwnHold and BringUp.
#include <arm/bridge_command_t.hpp>
#include <arm/bridge_status_t.hpp>
#include <arm/joint_command_t.hpp>
#include <arm/joint_state_t.hpp>

#include <memory>
#include <string>

#include "arm_can/can_bus.hpp"
#include "arm_can/candump_log.hpp"
#include "arm_can/motor_protocol.hpp"
#include "arm_config/config.hpp"
#include "arm_lcm/channels.hpp"
#include "arm_lcm/drop_reporter.hpp"
#include "arm_lcm/lcm_bus.hpp"
#include "arm_loop/clock.hpp"
#include "arm_loop/deadline.hpp"
#include "arm_loop/loop_clock.hpp"
#include "arm_loop/round_trip_meter.hpp"
#include "arm_safety/command_gate.hpp"
#include "arming_supervisor.hpp"
#include "axis_supervisor.hpp"
#include "bring_up.hpp"
#include "can_link.hpp"
#include "drive_torque_sender.hpp"
#include "own_hold.hpp"
#include "warning_limiter.hpp"

namespace arm {

class BridgeNode {
 public:
  BridgeNode(const SystemConfig& config, LcmBus& bus, can::CanBus& can, std::unique_ptr<can::MotorProtocol> protocol,
             can::CandumpLog* can_log, const ClockSource& clock);

  // Starts disarmed unless arm_on_start: a bridge restarted by a supervisor must not re-arm by itself.
  int run(int stop_fd, bool arm_on_start);

  // The loop's steps, public so that tests drive them with their own clock and a fake bus.
  void start(int64_t now_ns);
  void onTick(int64_t now_ns);
  void receiveFrames(int64_t now_ns);
  // Handles the LCM messages waiting (ARM_COMMAND, ARM_BRIDGE_COMMAND) as of now_ns.
  void handleLcm(int64_t now_ns);
  void publishStatus(int64_t now_ns);
  BridgeState state() const { return arming_.state(); }
  const Fault& fault() const { return arming_.fault(); }  // the latched cause, while in Fault
  const std::string& message() const { return message_; }
  const AxisStatus& axis(int i) const { return axes_.axis(i); }
  const OwnHold& ownHold() const { return own_hold_; }
  int64_t torqueReports() const { return drive_torque_.published(); }
  double busLoad(int64_t now_ns) { return link_.load(now_ns); }

  // Operator requests, as ARM_BRIDGE_COMMAND carries them. While commands from a session that started
  // before the bridge are arriving (start-up guard) or two controllers conflict, arming waits: it happens
  // once ARM_COMMAND has been silent for bridge.command_timeout_ms.
  void arm(int64_t now_ns);
  const CommandGate& gate() const { return gate_; }
  bool guarded() const { return gate_.state() == LinkState::Guarded; }
  void disarm(int64_t now_ns, const std::string& why);

  // Bring-up, with the bridge disarmed (refused otherwise, saying why): the nodes on the bus, each axis's errors,
  // ODrive's calibration of one joint, an MIT joint's zero. The outcome goes into the status's message.
  void scan(int64_t now_ns);
  void readErrors(int64_t now_ns);
  void calibrate(int joint, int64_t now_ns);
  void setZero(int joint, int64_t now_ns);

 private:
  void onCommand(const uint8_t* data, size_t size);
  void onBridgeCommand(const uint8_t* data, size_t size);
  void onFrame(const can::CanFrame& frame, int64_t received_ns, int64_t now_ns);
  bool refuseWhileArmed(const std::string& action, int64_t now_ns);
  void finishBringUp(int64_t now_ns);
  bool send(const can::CanFrame& frame, int64_t now_ns) { return link_.send(frame, now_ns); }
  void sendArmFrames(int64_t now_ns, bool only_open_loop);
  void sendCommands(int64_t now_ns, bool zero);  // command_, or zero torque
  void sendCommand(int64_t now_ns, const ActuatorCommand& command, int64_t seq);  // `seq`: what the state reports
  void sendRound(int64_t now_ns);  // drives that only answer: the newest command to every axis, once a period
  void sendHold(int64_t now_ns);   // OwnHold's position hold to every axis (for drives that only answer: a round)
  // The state the commands in force answer, for OwnHold: -1 when no command of the controller's applies.
  int64_t answeredStateSeq(int64_t now_ns) const;
  // OwnHold's look at the interval that ran from state `state_seq` to the one about to be published.
  void watchLoop(int64_t state_seq, int64_t now_ns);
  // Why the protocol cannot carry this command to some axis, or nullptr.
  const char* unexpressible(const ActuatorCommand& command) const;
  // What of it some drive's range cuts (MotorProtocol::fitToRange), or nullptr.
  const char* beyondDriveRange(const ActuatorCommand& command) const;
  // Axis `axis`'s share, motor side, fitted to its drive's range (`cut`: what was cut, if asked).
  can::MotorCommand motorCommand(int axis, const ActuatorCommand& command, const char** cut = nullptr) const;
  void fault(int64_t now_ns, const Fault& why);  // latched: the first cause is the one to fix
  void sendEveryAxisIdle(int64_t now_ns);  // zero torque, then IDLE, to every axis
  void setState(BridgeState state, const std::string& note, int64_t now_ns);
  void showChange(bool changed, int64_t now_ns);  // a new state or message: words it, logs it, publishes it
  void checkAxes(int64_t now_ns);
  void checkCanLink(int64_t now_ns);  // the interface down (fault) or back up (still fault, says to re-arm)
  void publishStateIfComplete(int64_t now_ns, int64_t received_ns);  // received_ns: the round's last frame
  void updateGate(int64_t now_ns);
  void clearErrorsAndStart(int64_t now_ns);
  const char* sessionName() const;  // the status's command_session
  void reserveStatus();             // sizes the status's arrays once, so that publishing it does not allocate

  SystemConfig config_;
  Channels channels_;
  LcmBus& bus_;
  std::unique_ptr<can::MotorProtocol> protocol_;
  LoopClock clock_;
  Publisher<arm::joint_state_t> state_publisher_;
  Publisher<arm::bridge_status_t> status_publisher_;
  DriveTorqueSender drive_torque_;

  AxisSupervisor axes_;
  OwnHold own_hold_;
  CanLink link_;
  ArmingSupervisor arming_;
  BringUp bring_up_;
  std::string message_;  // the state's in words, made when it changes
  int64_t lcm_now_ns_ = 0;  // the loop's clock while handleLcm() runs the LCM handlers

  CommandGate gate_;
  ActuatorCommand command_;  // the newest command let through, limited
  // Armed when it was: a poll resends it only while it is younger than command_timeout; never applied is stale.
  Deadline command_applied_{msToNs(config_.bridge.command_timeout_ms)};
  int64_t command_seq_ = -1;
  int64_t command_state_seq_ = -1;  // the state command_ answers
  int64_t sent_state_seq_ = -1;     // the state the command the drives last got answers
  // Armed at the newest command of the session followed (a late one too): the controller lives.
  Deadline followed_{msToNs(config_.bridge.idle_timeout_ms)};
  int64_t period_ns_;
  int64_t answer_wait_ns_;
  int64_t last_round_ns_ = -1;   // drives that only answer: when the last round went out
  bool command_unsent_ = false;  // a command answering the newest state, not yet sent

  arm::joint_state_t state_msg_;
  arm::joint_command_t command_msg_;
  arm::bridge_command_t bridge_command_msg_;
  arm::bridge_status_t status_msg_;
  int64_t seq_ = 0;  // the next state's
  int64_t applied_command_seq_ = -1;

  int64_t states_published_ = 0;
  DropReporter drops_;
  WarningLimiter unexpressible_warnings_;
  WarningLimiter fitted_warnings_;
  int64_t operator_command_utime_ = 0;
  RoundTripMeter round_trip_;
  LatencyHistogram tick_jitter_;
};

}  // namespace arm
