#pragma once
// ODrive "CAN Simple" protocol (firmware 0.6): pure encode and decode functions, no I/O.
// Frames are classic, 11-bit: id = node_id << 5 | cmd_id. Payloads are little-endian.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "arm_can/can_frame.hpp"

namespace arm::can::odrive {

enum class Cmd : uint8_t {
  Heartbeat = 0x001,
  Estop = 0x002,
  GetError = 0x003,
  SetAxisState = 0x007,
  GetEncoderEstimates = 0x009,
  SetControllerMode = 0x00B,
  SetInputPos = 0x00C,
  SetInputTorque = 0x00E,
  ClearErrors = 0x018,
  SetPosGain = 0x01A,
  SetVelGains = 0x01B,
  GetTorques = 0x01C,  // cyclic at axis.config.can.torques_msg_rate_ms (0: off, ODrive's default), or on RTR
};

enum class AxisState : uint8_t {
  Undefined = 0,
  Idle = 1,
  StartupSequence = 2,
  FullCalibrationSequence = 3,
  MotorCalibration = 4,
  EncoderIndexSearch = 6,
  EncoderOffsetCalibration = 7,
  ClosedLoopControl = 8,
  LockinSpin = 9,
  EncoderDirFind = 10,
  Homing = 11,
  EncoderHallPolarityCalibration = 12,
  EncoderHallPhaseCalibration = 13,
  AnticoggingCalibration = 14,
};

enum class ControlMode : uint32_t { VoltageControl = 0, TorqueControl = 1, VelocityControl = 2, PositionControl = 3 };
enum class InputMode : uint32_t { Inactive = 0, Passthrough = 1 };

// ODriveError bit flags (axis error / active errors / disarm reason).
namespace error {
inline constexpr uint32_t kInitializing = 0x1;
inline constexpr uint32_t kSystemLevel = 0x2;
inline constexpr uint32_t kTimingError = 0x4;
inline constexpr uint32_t kMissingEstimate = 0x8;
inline constexpr uint32_t kBadConfig = 0x10;
inline constexpr uint32_t kDrvFault = 0x20;
inline constexpr uint32_t kMissingInput = 0x40;
inline constexpr uint32_t kDcBusOverVoltage = 0x100;
inline constexpr uint32_t kDcBusUnderVoltage = 0x200;
inline constexpr uint32_t kDcBusOverCurrent = 0x400;
inline constexpr uint32_t kDcBusOverRegenCurrent = 0x800;
inline constexpr uint32_t kCurrentLimitViolation = 0x1000;
inline constexpr uint32_t kMotorOverTemp = 0x2000;
inline constexpr uint32_t kInverterOverTemp = 0x4000;
inline constexpr uint32_t kVelocityLimitViolation = 0x8000;
inline constexpr uint32_t kPositionLimitViolation = 0x10000;
inline constexpr uint32_t kWatchdogTimerExpired = 0x1000000;
inline constexpr uint32_t kEstopRequested = 0x2000000;
inline constexpr uint32_t kSpinoutDetected = 0x4000000;
inline constexpr uint32_t kBrakeResistorDisarmed = 0x8000000;
inline constexpr uint32_t kThermistorDisconnected = 0x10000000;
inline constexpr uint32_t kCalibrationError = 0x40000000;
}  // namespace error

inline constexpr uint8_t kMaxNodeId = 0x3F;
inline constexpr uint32_t kMaxStandardId = 0x7FF;

// The data length (DLC) each encoder writes. Decoders accept any len >= the bytes their signals use.
namespace dlc {
inline constexpr uint8_t kHeartbeat = 8;            // DBC: 8 (signals use bytes 0..6, byte 7 reserved)
inline constexpr uint8_t kEstop = 0;                // DBC: 0
inline constexpr uint8_t kGetErrorRequest = 0;      // RTR; ODrive's own Arduino library sends RTR with length 0
inline constexpr uint8_t kErrorStatus = 8;          // DBC: 8
inline constexpr uint8_t kSetAxisState = 4;         // one u32, as ODrive's examples send it (the DBC declares 8)
inline constexpr uint8_t kEncoderEstimates = 8;     // DBC: 8
inline constexpr uint8_t kSetControllerMode = 8;    // DBC: 8
inline constexpr uint8_t kSetInputTorque = 4;       // one f32, as ODrive's ROS node sends it (the DBC declares 8)
inline constexpr uint8_t kSetInputPos = 8;          // DBC: 8
inline constexpr uint8_t kSetPosGain = 4;           // one f32
inline constexpr uint8_t kSetVelGains = 8;          // DBC: 8
inline constexpr uint8_t kClearErrors = 1;          // DBC: 1
inline constexpr uint8_t kTorques = 8;              // DBC: 8
inline constexpr uint8_t kGetTorquesRequest = 0;    // RTR, as for Get_Error
}  // namespace dlc

// Encoders do not check node_id: validate it once (config time) with this. A node_id above kMaxNodeId
// would give an id beyond 11 bits, which the decoders reject.
constexpr bool isValidNodeId(uint8_t node_id) { return node_id <= kMaxNodeId; }

constexpr uint32_t frameId(uint8_t node_id, Cmd cmd) { return uint32_t{node_id} << 5 | static_cast<uint32_t>(cmd); }
constexpr uint8_t nodeOf(uint32_t id) { return static_cast<uint8_t>(id >> 5); }
constexpr uint8_t cmdOf(uint32_t id) { return static_cast<uint8_t>(id & 0x1F); }

struct Heartbeat {
  uint32_t axis_error = 0;
  AxisState axis_state = AxisState::Undefined;
  uint8_t procedure_result = 0;
  bool trajectory_done = false;
  bool operator==(const Heartbeat&) const = default;
};
struct EncoderEstimates {
  float position_turns = 0.0f;
  float velocity_turns_s = 0.0f;
  bool operator==(const EncoderEstimates&) const = default;
};
// Set_Input_Pos: the position controller's input. Its feed-forwards travel as int16 in thousandths, so each
// spans +-32.767 (kMaxFeedForward); the encoder refuses nothing: callers check the range first.
struct InputPos {
  float position_turns = 0.0f;
  float velocity_ff_turns_s = 0.0f;  // 0.001 rev/s per count
  float torque_ff_Nm = 0.0f;         // 0.001 N m per count
  bool operator==(const InputPos&) const = default;
};
inline constexpr double kMaxFeedForward = 32.767;
struct VelGains {
  float vel_gain = 0.0f;             // N m / (rev/s)
  float vel_integrator_gain = 0.0f;  // N m / rev
  bool operator==(const VelGains&) const = default;
};
// Get_Torques, motor side: what the torque controller was told, and the torque the drive estimates it gives.
struct Torques {
  float torque_target_Nm = 0.0f;
  float torque_estimate_Nm = 0.0f;
  bool operator==(const Torques&) const = default;
};
struct ErrorStatus {
  uint32_t active_errors = 0;
  uint32_t disarm_reason = 0;
  bool operator==(const ErrorStatus&) const = default;
};

// Host -> drive.
CanFrame encodeEstop(uint8_t node_id);
CanFrame encodeGetErrorRequest(uint8_t node_id);  // RTR
CanFrame encodeGetTorquesRequest(uint8_t node_id);  // RTR
CanFrame encodeSetAxisState(uint8_t node_id, AxisState state);
CanFrame encodeSetControllerMode(uint8_t node_id, ControlMode control, InputMode input);
CanFrame encodeSetInputTorque(uint8_t node_id, float torque_Nm);
CanFrame encodeSetInputPos(uint8_t node_id, const InputPos& input);
CanFrame encodeSetPosGain(uint8_t node_id, float pos_gain);  // (rev/s) / rev
CanFrame encodeSetVelGains(uint8_t node_id, const VelGains& gains);
CanFrame encodeClearErrors(uint8_t node_id, bool identify = false);
// Drive -> host.
CanFrame encodeHeartbeat(uint8_t node_id, const Heartbeat& heartbeat);
CanFrame encodeEncoderEstimates(uint8_t node_id, const EncoderEstimates& estimates);
CanFrame encodeErrorStatus(uint8_t node_id, const ErrorStatus& status);
CanFrame encodeTorques(uint8_t node_id, const Torques& torques);

// Each decode checks the command id, the length and (for floats) finiteness; nothing on mismatch.
// RTR frames, error frames, ids beyond 11 bits and len > 8 are never decoded. Extra bytes are ignored.
std::optional<Heartbeat> decodeHeartbeat(const CanFrame& frame);
std::optional<EncoderEstimates> decodeEncoderEstimates(const CanFrame& frame);
std::optional<ErrorStatus> decodeErrorStatus(const CanFrame& frame);
std::optional<Torques> decodeTorques(const CanFrame& frame);
std::optional<AxisState> decodeSetAxisState(const CanFrame& frame);
std::optional<float> decodeSetInputTorque(const CanFrame& frame);
std::optional<InputPos> decodeSetInputPos(const CanFrame& frame);
std::optional<float> decodeSetPosGain(const CanFrame& frame);
std::optional<VelGains> decodeSetVelGains(const CanFrame& frame);
std::optional<std::pair<ControlMode, InputMode>> decodeSetControllerMode(const CanFrame& frame);
std::optional<bool> decodeClearErrors(const CanFrame& frame);  // the identify flag
// The payload-less host -> drive messages, as a drive (or its emulator) recognises them.
bool isEstop(const CanFrame& frame);            // data frame, cmd 0x002, any len
bool isGetErrorRequest(const CanFrame& frame);  // RTR frame, cmd 0x003, any DLC (ODrive ignores it)
bool isGetTorquesRequest(const CanFrame& frame);  // RTR frame, cmd 0x01C, any DLC

// Words for an operator: "WATCHDOG_TIMER_EXPIRED | DRV_FAULT", or "none". Known flags from the highest bit
// down, then any unknown bits together as one hex number ("0x80").
std::string describeErrors(uint32_t errors);
const char* toString(AxisState state);  // ODrive's name without "AXIS_STATE_"; "UNKNOWN" otherwise

}  // namespace arm::can::odrive
