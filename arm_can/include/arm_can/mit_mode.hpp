#pragma once
// "MIT mode" (the MIT Mini Cheetah motor controller; CubeMars/T-Motor AK actuators): pure encode and decode
// functions, no I/O. Classic frames, 11-bit id = the motor's CAN id, DLC 8, big-endian bit fields. The facts and
// their sources are in the project's shared notes (mit-mode.md).
//   command: p 16 | v 12 | kp 12 | kd 12 | t 12, the drive applying t + kp (p - theta) + kd (v - omega) [N m]
//   reply:   id 8 | p 16 | v 12 | t 12 [| temperature 8 | error 8]
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "arm_can/can_frame.hpp"

namespace arm::can::mit {

// The ranges a drive maps its fields onto; they differ by model and firmware, so every one can be set.
struct Ranges {
  double position_rad = 12.5;   // p in [-position_rad, +position_rad]
  double velocity_rad_s = 50.0;
  double torque_Nm = 18.0;
  double kp_max = 500.0;        // kp in [0, kp_max]
  double kd_max = 5.0;
};

struct Preset {
  const char* name;
  Ranges ranges;
};
// AK80-9, AK60-6, AK10-9, AK70-10 (CubeMars manual) and the Mini Cheetah (Katz firmware).
const std::vector<Preset>& presets();
std::optional<Ranges> presetNamed(const std::string& name);

struct Command {
  double position_rad = 0, velocity_rad_s = 0, kp = 0, kd = 0, torque_Nm = 0;
};

struct Reply {
  uint8_t driver_id = 0;
  double position_rad = 0, velocity_rad_s = 0, torque_Nm = 0;
  std::optional<uint8_t> temperature_raw;  // newer CubeMars firmware (DLC 8); its scaling is unconfirmed
  std::optional<uint8_t> error_code;       // 0 none, 1 over-temperature, 2 over-current, ... (DLC 8)
};

// The firmware's conversions: encode truncates toward zero after the caller clamped; decode is linear.
uint32_t toUnsigned(double x, double lo, double hi, int bits);
double fromUnsigned(uint32_t u, double lo, double hi, int bits);

// Each field clamped into its range first (a NaN counts as 0). Never equal, byte for byte, to one of the special
// frames below: that one command (every field at its top) goes out with its torque one step lower.
CanFrame encodeCommand(uint8_t motor_id, const Command& command, const Ranges& ranges);
// The zero command: no stiffness, no damping, no torque. Sent before entering motor mode, as a drive
// remembers its last command.
CanFrame zeroCommand(uint8_t motor_id, const Ranges& ranges);
// A command as the drive unpacks it: DLC 8 and not a special frame.
std::optional<Command> decodeCommand(const CanFrame& frame, const Ranges& ranges);
CanFrame enterMotorMode(uint8_t motor_id);
CanFrame exitMotorMode(uint8_t motor_id);
CanFrame setZero(uint8_t motor_id);
bool isSpecialFrame(const CanFrame& frame);

// What a drive sends (its emulator uses it): not clamped, so a value beyond its range wraps, as the firmware's
// does. DLC 8 carries the temperature and error bytes, DLC 6 not.
CanFrame encodeReply(uint32_t can_id, const Reply& reply, const Ranges& ranges, uint8_t dlc);

// A reply is 6 bytes, or 8 with temperature and error; anything else (or a remote or error frame) is refused.
// Values at the range ends wrap in the drive: decoded as they are, in range.
std::optional<Reply> decodeReply(const CanFrame& frame, const Ranges& ranges);

}  // namespace arm::can::mit
