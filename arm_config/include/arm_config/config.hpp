#pragma once
// The one TOML configuration file that every process reads (config/arm.toml holds the defaults). The sections
// that concern one process alone are declared beside it, with their readers: plant_config.hpp,
// controller_config.hpp and bridge_config.hpp; the shared sections are here.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "arm_config/config_error.hpp"
#include "arm_loop/realtime.hpp"
#include "arm_math/computed_torque_control.hpp"
#include "arm_math/dynamics_config.hpp"
#include "arm_math/joint_control.hpp"
#include "arm_math/joint_limits.hpp"
#include "arm_math/kinematics.hpp"
#include "arm_math/motion_settings.hpp"
#include "arm_math/torque_guard.hpp"
#include "arm_math/trapezoidal_profile.hpp"
#include "bridge_config.hpp"
#include "controller_config.hpp"
#include "plant_config.hpp"

namespace arm {

struct LcmConfig {
  std::string url;             // "" = LCM's own default (host-local multicast, ttl=0)
  std::string channel_prefix;  // prepended to every channel name, so several arms can share a network
};

struct LoopConfig {
  double rate_hz = 1000.0;  // state/command rate of the plant (and bridge); the controller's nominal tick
  double period_s() const { return 1.0 / rate_hz; }
  // A sender on this loop sends one message a period, so one younger than that has nothing newer behind it
  // (or, when the sender jittered, one more that is answered too: never a backlog).
  int64_t catchUpAgeUs() const { return static_cast<int64_t>(1e6 / rate_hz); }
};

// [can.mit]: MIT-mode drives (CubeMars AK series, the Mini Cheetah controller). Each joint names its model, whose
// ranges (arm_can/mit_mode.hpp, presets) are resolved into the arrays here, or "custom", whose ranges come from
// [can.mit.custom]. The ranges must match the drive's firmware, or every value is scaled wrong.
struct MitConfig {
  std::array<std::string, kNumJoints> models{"AK80-9", "AK80-9", "AK80-9"};
  JointVector position_rad = JointVector::Constant(12.5);  // p in [-position_rad, position_rad], output side
  JointVector velocity_rad_s = JointVector::Constant(50.0);
  JointVector torque_Nm = JointVector::Constant(18.0);
  JointVector kp_max = JointVector::Constant(500.0);  // N m / rad
  JointVector kd_max = JointVector::Constant(5.0);    // N m s / rad
  bool reply_on_master = true;  // replies come on master_id (the Katz firmware), or on each motor's own id
  int master_id = 0;
};

// How each joint maps to its motor driver on the CAN bus (shared by arm-bridge and the emulator).
struct CanConfig {
  std::string interface = "vcan0";
  double bitrate_bps = 1e6;
  std::string protocol = "odrive";
  std::array<int, kNumJoints> node_ids{1, 2, 3};
  JointVector gear_ratios = JointVector::Ones();  // motor turns per joint turn
  std::array<int, kNumJoints> directions{1, 1, 1};  // +1 or -1: motor sense against the joint's
  JointVector zero_offsets_turns = JointVector::Zero();  // motor position at joint angle 0
  JointVector torque_limits_Nm = JointVector::Constant(20.0);  // joint side, enforced before sending
  MitConfig mit;
};

// What the plant and the bridge do about commands that break a limit, and how they tell two controllers.
struct SafetyConfig {
  LimitPolicy on_limit = LimitPolicy::Clamp;  // cut the offending joint's torque, or refuse the whole command
  double conflict_window_ms = 100.0;          // two signs of a second controller within this: conflict
};

// [security]: signed messages (arm_signing/message_auth.hpp). Without key_file nothing is signed or checked.
struct SecurityConfig {
  std::string key_file;         // 32 bytes, mode 0600 or narrower; a relative path is from the config file's folder
  std::string accept_key_file;  // a second key, accepted but never used for sending, while keys are rotated
  double max_clock_offset_s = 2.0;  // a signed message's counter (its sender's clock) may be this far from ours
};

struct SystemConfig {
  LcmConfig lcm;
  LoopConfig loop;
  ArmGeometry geometry;
  JointLimits limits;
  DynamicsConfig dynamics;  // the arm's physical parameters: the plant simulates them, the controller models them
  PlantConfig plant;
  ControllerConfig controller;
  CanConfig can;
  BridgeConfig bridge;
  SafetyConfig safety;
  RealtimeConfig realtime;
  SecurityConfig security;
};

// Parses TOML text into a config over the defaults. Unknown keys, wrong types and impossible values
// throw ConfigError. `overrides` are "dotted.key = value" TOML lines applied on top of the text.
SystemConfig parseConfig(const std::string& toml_text, const std::string& source_name,
                         const std::vector<std::string>& overrides = {});
SystemConfig loadConfigFile(const std::string& path, const std::vector<std::string>& overrides = {});
// A channel prefix is printable: a control character (a NUL, a line end) would cut or bend every channel's name in
// LCM. Throws ConfigError naming `source` (a config key or a flag) and the first such byte.
void checkChannelPrefix(const std::string& prefix, const std::string& source);

// The motion controller's part of the config.
inline MotionControllerConfig motionControllerConfig(const SystemConfig& config) {
  return {config.loop.period_s(), config.geometry, config.limits, config.dynamics, config.controller};
}

}  // namespace arm
