// ODrive "CAN Simple" (firmware 0.6) codec. Layouts follow ODrive's CAN protocol page and its
// odrive-cansimple DBC: every multi-byte value is little-endian, floats are IEEE 754 binary32.
// Bytes are assembled with explicit shifts, so the host's byte order never matters.
#include "arm_can/odrive_cansimple.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <limits>

namespace arm::can::odrive {
namespace {

static_assert(sizeof(float) == 4 && std::numeric_limits<float>::is_iec559, "floats must be IEEE 754 binary32");

using Data = std::array<uint8_t, 8>;

void putU32(Data& data, std::size_t offset, uint32_t value) {
  data[offset + 0] = static_cast<uint8_t>(value);
  data[offset + 1] = static_cast<uint8_t>(value >> 8);
  data[offset + 2] = static_cast<uint8_t>(value >> 16);
  data[offset + 3] = static_cast<uint8_t>(value >> 24);
}

uint32_t getU32(const Data& data, std::size_t offset) {
  return uint32_t{data[offset + 0]} | uint32_t{data[offset + 1]} << 8 | uint32_t{data[offset + 2]} << 16 |
         uint32_t{data[offset + 3]} << 24;
}

void putF32(Data& data, std::size_t offset, float value) { putU32(data, offset, std::bit_cast<uint32_t>(value)); }

// Nothing for NaN or +-Inf: a drive never reports them, and they must not reach a control loop.
std::optional<float> getFiniteF32(const Data& data, std::size_t offset) {
  const float value = std::bit_cast<float>(getU32(data, offset));
  if (!std::isfinite(value)) return std::nullopt;
  return value;
}

CanFrame makeFrame(uint8_t node_id, Cmd cmd, uint8_t len) {
  CanFrame frame;
  frame.id = frameId(node_id, cmd);
  frame.len = len;
  return frame;
}

// A frame a decoder may read: a classic 11-bit data frame of this command carrying at least min_len bytes.
bool isDataFrameOf(const CanFrame& frame, Cmd cmd, uint8_t min_len) {
  return !frame.error && !frame.rtr && frame.id <= kMaxStandardId && frame.len <= 8 &&
         cmdOf(frame.id) == static_cast<uint8_t>(cmd) && frame.len >= min_len;
}

// Bytes each message's signals occupy (the decoders' minimum length).
constexpr uint8_t kHeartbeatNeeds = 7;  // Axis_Error 0-3, Axis_State 4, Procedure_Result 5, Trajectory_Done 6.0
constexpr uint8_t kEncoderEstimatesNeeds = 8;
constexpr uint8_t kErrorStatusNeeds = 8;
constexpr uint8_t kSetAxisStateNeeds = 4;
constexpr uint8_t kSetControllerModeNeeds = 8;
constexpr uint8_t kSetInputTorqueNeeds = 4;
constexpr uint8_t kClearErrorsNeeds = 1;
constexpr uint8_t kSetInputPosNeeds = 8;
constexpr uint8_t kSetPosGainNeeds = 4;
constexpr uint8_t kSetVelGainsNeeds = 8;
constexpr uint8_t kTorquesNeeds = 8;

// A request: an RTR frame of this command, classic 11-bit, any DLC.
bool isRequestOf(const CanFrame& frame, Cmd cmd) {
  return frame.rtr && !frame.error && frame.id <= kMaxStandardId && frame.len <= 8 &&
         cmdOf(frame.id) == static_cast<uint8_t>(cmd);
}

// A feed-forward in thousandths, as Set_Input_Pos carries it; the caller kept it within +-32.767.
int16_t thousandths(float value) {
  const double counts = std::clamp(std::round(static_cast<double>(value) * 1000.0), -32768.0, 32767.0);
  return static_cast<int16_t>(counts);
}
void putI16(Data& data, std::size_t offset, int16_t value) {
  const auto u = static_cast<uint16_t>(value);
  data[offset] = static_cast<uint8_t>(u);
  data[offset + 1] = static_cast<uint8_t>(u >> 8);
}
int16_t getI16(const Data& data, std::size_t offset) {
  return static_cast<int16_t>(static_cast<uint16_t>(data[offset] | data[offset + 1] << 8));
}

struct ErrorName {
  uint32_t flag;
  const char* name;
};

// Highest bit first, the order describeErrors prints them in.
constexpr std::array<ErrorName, 22> kErrorNames{{
    {error::kCalibrationError, "CALIBRATION_ERROR"},
    {error::kThermistorDisconnected, "THERMISTOR_DISCONNECTED"},
    {error::kBrakeResistorDisarmed, "BRAKE_RESISTOR_DISARMED"},
    {error::kSpinoutDetected, "SPINOUT_DETECTED"},
    {error::kEstopRequested, "ESTOP_REQUESTED"},
    {error::kWatchdogTimerExpired, "WATCHDOG_TIMER_EXPIRED"},
    {error::kPositionLimitViolation, "POSITION_LIMIT_VIOLATION"},
    {error::kVelocityLimitViolation, "VELOCITY_LIMIT_VIOLATION"},
    {error::kInverterOverTemp, "INVERTER_OVER_TEMP"},
    {error::kMotorOverTemp, "MOTOR_OVER_TEMP"},
    {error::kCurrentLimitViolation, "CURRENT_LIMIT_VIOLATION"},
    {error::kDcBusOverRegenCurrent, "DC_BUS_OVER_REGEN_CURRENT"},
    {error::kDcBusOverCurrent, "DC_BUS_OVER_CURRENT"},
    {error::kDcBusUnderVoltage, "DC_BUS_UNDER_VOLTAGE"},
    {error::kDcBusOverVoltage, "DC_BUS_OVER_VOLTAGE"},
    {error::kMissingInput, "MISSING_INPUT"},
    {error::kDrvFault, "DRV_FAULT"},
    {error::kBadConfig, "BAD_CONFIG"},
    {error::kMissingEstimate, "MISSING_ESTIMATE"},
    {error::kTimingError, "TIMING_ERROR"},
    {error::kSystemLevel, "SYSTEM_LEVEL"},
    {error::kInitializing, "INITIALIZING"},
}};

std::string hex(uint32_t value) {
  static constexpr char kDigits[] = "0123456789ABCDEF";
  std::string digits;
  do {
    digits.insert(digits.begin(), kDigits[value & 0xF]);
    value >>= 4;
  } while (value != 0);
  return "0x" + digits;
}

}  // namespace

// ---- Host -> drive -------------------------------------------------------------------------------------

CanFrame encodeEstop(uint8_t node_id) { return makeFrame(node_id, Cmd::Estop, dlc::kEstop); }

CanFrame encodeGetErrorRequest(uint8_t node_id) {
  CanFrame frame = makeFrame(node_id, Cmd::GetError, dlc::kGetErrorRequest);
  frame.rtr = true;
  return frame;
}

CanFrame encodeGetTorquesRequest(uint8_t node_id) {
  CanFrame frame = makeFrame(node_id, Cmd::GetTorques, dlc::kGetTorquesRequest);
  frame.rtr = true;
  return frame;
}

CanFrame encodeSetAxisState(uint8_t node_id, AxisState state) {
  CanFrame frame = makeFrame(node_id, Cmd::SetAxisState, dlc::kSetAxisState);
  putU32(frame.data, 0, static_cast<uint32_t>(state));  // Axis_Requested_State, u32
  return frame;
}

CanFrame encodeSetControllerMode(uint8_t node_id, ControlMode control, InputMode input) {
  CanFrame frame = makeFrame(node_id, Cmd::SetControllerMode, dlc::kSetControllerMode);
  putU32(frame.data, 0, static_cast<uint32_t>(control));  // Control_Mode, u32
  putU32(frame.data, 4, static_cast<uint32_t>(input));    // Input_Mode, u32
  return frame;
}

CanFrame encodeSetInputTorque(uint8_t node_id, float torque_Nm) {
  CanFrame frame = makeFrame(node_id, Cmd::SetInputTorque, dlc::kSetInputTorque);
  putF32(frame.data, 0, torque_Nm);  // Input_Torque, f32 [Nm]
  return frame;
}

CanFrame encodeSetInputPos(uint8_t node_id, const InputPos& input) {
  CanFrame frame = makeFrame(node_id, Cmd::SetInputPos, dlc::kSetInputPos);
  putF32(frame.data, 0, input.position_turns);                   // Input_Pos, f32 [rev]
  putI16(frame.data, 4, thousandths(input.velocity_ff_turns_s));  // Vel_FF, i16 [0.001 rev/s]
  putI16(frame.data, 6, thousandths(input.torque_ff_Nm));         // Torque_FF, i16 [0.001 N m]
  return frame;
}

CanFrame encodeSetPosGain(uint8_t node_id, float pos_gain) {
  CanFrame frame = makeFrame(node_id, Cmd::SetPosGain, dlc::kSetPosGain);
  putF32(frame.data, 0, pos_gain);  // Pos_Gain, f32 [(rev/s)/rev]
  return frame;
}

CanFrame encodeSetVelGains(uint8_t node_id, const VelGains& gains) {
  CanFrame frame = makeFrame(node_id, Cmd::SetVelGains, dlc::kSetVelGains);
  putF32(frame.data, 0, gains.vel_gain);             // Vel_Gain, f32 [N m/(rev/s)]
  putF32(frame.data, 4, gains.vel_integrator_gain);  // Vel_Integrator_Gain, f32 [N m/rev]
  return frame;
}

CanFrame encodeClearErrors(uint8_t node_id, bool identify) {
  CanFrame frame = makeFrame(node_id, Cmd::ClearErrors, dlc::kClearErrors);
  frame.data[0] = identify ? 1 : 0;  // Identify, u8
  return frame;
}

// ---- Drive -> host -------------------------------------------------------------------------------------

CanFrame encodeHeartbeat(uint8_t node_id, const Heartbeat& heartbeat) {
  CanFrame frame = makeFrame(node_id, Cmd::Heartbeat, dlc::kHeartbeat);
  putU32(frame.data, 0, heartbeat.axis_error);                      // Axis_Error, u32
  frame.data[4] = static_cast<uint8_t>(heartbeat.axis_state);       // Axis_State, u8
  frame.data[5] = heartbeat.procedure_result;                       // Procedure_Result, u8
  frame.data[6] = heartbeat.trajectory_done ? 0x01 : 0x00;          // Trajectory_Done_Flag, bit 48
  return frame;
}

CanFrame encodeEncoderEstimates(uint8_t node_id, const EncoderEstimates& estimates) {
  CanFrame frame = makeFrame(node_id, Cmd::GetEncoderEstimates, dlc::kEncoderEstimates);
  putF32(frame.data, 0, estimates.position_turns);    // Pos_Estimate, f32 [rev]
  putF32(frame.data, 4, estimates.velocity_turns_s);  // Vel_Estimate, f32 [rev/s]
  return frame;
}

CanFrame encodeErrorStatus(uint8_t node_id, const ErrorStatus& status) {
  CanFrame frame = makeFrame(node_id, Cmd::GetError, dlc::kErrorStatus);
  putU32(frame.data, 0, status.active_errors);  // Active_Errors, u32
  putU32(frame.data, 4, status.disarm_reason);  // Disarm_Reason, u32
  return frame;
}

CanFrame encodeTorques(uint8_t node_id, const Torques& torques) {
  CanFrame frame = makeFrame(node_id, Cmd::GetTorques, dlc::kTorques);
  putF32(frame.data, 0, torques.torque_target_Nm);    // Torque_Target, f32 [N m]
  putF32(frame.data, 4, torques.torque_estimate_Nm);  // Torque_Estimate, f32 [N m]
  return frame;
}

// ---- Decoders ------------------------------------------------------------------------------------------

std::optional<Heartbeat> decodeHeartbeat(const CanFrame& frame) {
  if (!isDataFrameOf(frame, Cmd::Heartbeat, kHeartbeatNeeds)) return std::nullopt;
  Heartbeat heartbeat;
  heartbeat.axis_error = getU32(frame.data, 0);
  heartbeat.axis_state = static_cast<AxisState>(frame.data[4]);  // kept as sent, even if not a known state
  heartbeat.procedure_result = frame.data[5];
  heartbeat.trajectory_done = (frame.data[6] & 0x01) != 0;  // the other bits of byte 6 are not signals
  return heartbeat;
}

std::optional<EncoderEstimates> decodeEncoderEstimates(const CanFrame& frame) {
  if (!isDataFrameOf(frame, Cmd::GetEncoderEstimates, kEncoderEstimatesNeeds)) return std::nullopt;
  const auto position = getFiniteF32(frame.data, 0);
  const auto velocity = getFiniteF32(frame.data, 4);
  if (!position || !velocity) return std::nullopt;
  return EncoderEstimates{*position, *velocity};
}

std::optional<ErrorStatus> decodeErrorStatus(const CanFrame& frame) {
  if (!isDataFrameOf(frame, Cmd::GetError, kErrorStatusNeeds)) return std::nullopt;
  return ErrorStatus{getU32(frame.data, 0), getU32(frame.data, 4)};
}

std::optional<Torques> decodeTorques(const CanFrame& frame) {
  if (!isDataFrameOf(frame, Cmd::GetTorques, kTorquesNeeds)) return std::nullopt;
  const auto target = getFiniteF32(frame.data, 0);
  const auto estimate = getFiniteF32(frame.data, 4);
  if (!target || !estimate) return std::nullopt;
  return Torques{*target, *estimate};
}

std::optional<AxisState> decodeSetAxisState(const CanFrame& frame) {
  if (!isDataFrameOf(frame, Cmd::SetAxisState, kSetAxisStateNeeds)) return std::nullopt;
  const uint32_t state = getU32(frame.data, 0);
  if (state > 0xFF) return std::nullopt;  // AxisState is a u8: a larger request cannot be any state
  return static_cast<AxisState>(state);
}

std::optional<float> decodeSetInputTorque(const CanFrame& frame) {
  if (!isDataFrameOf(frame, Cmd::SetInputTorque, kSetInputTorqueNeeds)) return std::nullopt;
  return getFiniteF32(frame.data, 0);
}

std::optional<InputPos> decodeSetInputPos(const CanFrame& frame) {
  if (!isDataFrameOf(frame, Cmd::SetInputPos, kSetInputPosNeeds)) return std::nullopt;
  const auto position = getFiniteF32(frame.data, 0);
  if (!position) return std::nullopt;
  return InputPos{*position, static_cast<float>(getI16(frame.data, 4) * 0.001),
                  static_cast<float>(getI16(frame.data, 6) * 0.001)};
}

std::optional<float> decodeSetPosGain(const CanFrame& frame) {
  if (!isDataFrameOf(frame, Cmd::SetPosGain, kSetPosGainNeeds)) return std::nullopt;
  return getFiniteF32(frame.data, 0);
}

std::optional<VelGains> decodeSetVelGains(const CanFrame& frame) {
  if (!isDataFrameOf(frame, Cmd::SetVelGains, kSetVelGainsNeeds)) return std::nullopt;
  const auto gain = getFiniteF32(frame.data, 0);
  const auto integrator = getFiniteF32(frame.data, 4);
  if (!gain || !integrator) return std::nullopt;
  return VelGains{*gain, *integrator};
}

std::optional<std::pair<ControlMode, InputMode>> decodeSetControllerMode(const CanFrame& frame) {
  if (!isDataFrameOf(frame, Cmd::SetControllerMode, kSetControllerModeNeeds)) return std::nullopt;
  return std::pair{static_cast<ControlMode>(getU32(frame.data, 0)), static_cast<InputMode>(getU32(frame.data, 4))};
}

std::optional<bool> decodeClearErrors(const CanFrame& frame) {
  if (!isDataFrameOf(frame, Cmd::ClearErrors, kClearErrorsNeeds)) return std::nullopt;
  return frame.data[0] != 0;
}

bool isEstop(const CanFrame& frame) { return isDataFrameOf(frame, Cmd::Estop, 0); }

bool isGetErrorRequest(const CanFrame& frame) { return isRequestOf(frame, Cmd::GetError); }

bool isGetTorquesRequest(const CanFrame& frame) { return isRequestOf(frame, Cmd::GetTorques); }

// ---- Words ---------------------------------------------------------------------------------------------

std::string describeErrors(uint32_t errors) {
  if (errors == 0) return "none";
  std::string text;
  uint32_t unknown = errors;
  for (const auto& [flag, name] : kErrorNames) {
    if ((errors & flag) == 0) continue;
    if (!text.empty()) text += " | ";
    text += name;
    unknown &= ~flag;
  }
  if (unknown != 0) {
    if (!text.empty()) text += " | ";
    text += hex(unknown);
  }
  return text;
}

const char* toString(AxisState state) {
  switch (state) {
    case AxisState::Undefined: return "UNDEFINED";
    case AxisState::Idle: return "IDLE";
    case AxisState::StartupSequence: return "STARTUP_SEQUENCE";
    case AxisState::FullCalibrationSequence: return "FULL_CALIBRATION_SEQUENCE";
    case AxisState::MotorCalibration: return "MOTOR_CALIBRATION";
    case AxisState::EncoderIndexSearch: return "ENCODER_INDEX_SEARCH";
    case AxisState::EncoderOffsetCalibration: return "ENCODER_OFFSET_CALIBRATION";
    case AxisState::ClosedLoopControl: return "CLOSED_LOOP_CONTROL";
    case AxisState::LockinSpin: return "LOCKIN_SPIN";
    case AxisState::EncoderDirFind: return "ENCODER_DIR_FIND";
    case AxisState::Homing: return "HOMING";
    case AxisState::EncoderHallPolarityCalibration: return "ENCODER_HALL_POLARITY_CALIBRATION";
    case AxisState::EncoderHallPhaseCalibration: return "ENCODER_HALL_PHASE_CALIBRATION";
    case AxisState::AnticoggingCalibration: return "ANTICOGGING_CALIBRATION";
  }
  return "UNKNOWN";
}

}  // namespace arm::can::odrive
