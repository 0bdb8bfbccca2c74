#pragma once
// [plant], [plant.can] and [plant.obstacle]: arm-plant's settings, and their reader. SystemConfig (arm_config/config.hpp) holds one;
// config/arm.toml gives the defaults and docs/configuration.md each key.
#include "arm_math/types.hpp"
#include "wall_obstacle.hpp"

namespace arm {

class TableReader;  // arm_config/table_reader.hpp

// The plant's emulation of the motor drivers (arm-plant --can).
struct DriveEmulatorConfig {
  double heartbeat_rate_hz = 10.0;
  double encoder_rate_hz = 1000.0;
  double watchdog_timeout_ms = 100.0;  // ODrive's axis watchdog: disarm when the host goes silent
  // ODrive's axis.config.can.torques_msg_rate_ms: Get_Torques every this many ms of the plant's ticks; 0: off (a real
  // ODrive's default). 10 here: the emulator stands in for drives set up for identification.
  int torques_msg_rate_ms = 10;
  // ODrive's controller.config.vel_limit, set as docs/can-bridge.md sets it: this multiple of the arm's joint speed
  // limit (arm.joint_velocity_limit_rad_s), at the motor. An armed axis turning faster than vel_limit_tolerance times
  // vel_limit disarms with VELOCITY_LIMIT_VIOLATION (ODrive's overspeed error; its vel_limit_tolerance ships at 1.2);
  // 0: off (enable_overspeed_error = False). Their product must exceed 1: the drives back up the controller's
  // joint_velocity reflex, and must not trip before it.
  double vel_limit_share = 1.5;
  double vel_limit_tolerance = 1.2;
  double mit_timeout_ms = 0.0;  // MIT drives: no command for this long zeroes kp, kd and torque; 0: off (as shipped)
  int mit_reply_dlc = 8;        // 8: newer CubeMars firmware (temperature and error bytes); 6: the Katz firmware
};

inline constexpr int kMaxTorquesMsgRate_ms = 10'000;  // plant.can.torques_msg_rate_ms: a report every 10 s at most
inline constexpr int kMaxActuationDelayTicks = 50;  // plant.actuation_delay_us, in ticks of the loop

// How the simulated arm differs from its model ([dynamics]), as a real arm differs from the controller's
// model of it. All off by default: the plant is then the model exactly.
struct PlantDeviations {
  double payload_kg = 0.0;          // an extra mass at the end of link 3 that [dynamics] does not know about
  double actuation_delay_us = 0.0;  // a command acts this long after the state it answers (a fraction of a tick too)
  int encoder_counts_per_turn = 0;  // positions are measured in these steps; 0: exact
  double position_noise_rad = 0.0;  // standard deviation of the noise on each measured position
  double velocity_noise_rad_s = 0.0;
  int noise_seed = 1;               // the noise is pseudo-random, the same for the same seed
};

struct PlantConfig {
  PlantDeviations deviations;
  JointVector initial_position_rad = JointVector::Zero();
  JointVector torque_limit_Nm = JointVector::Constant(20.0);  // the actuators' limit: larger commands are clamped
  double command_timeout_ms = 50.0;   // no command for this long: zero torque
  double lockstep_resend_ms = 20.0;   // lockstep: republish an unanswered state after this long
  double status_rate_hz = 10.0;
  DriveEmulatorConfig can;
  WallObstacleConfig obstacle;  // [plant.obstacle]: a wall in the tool's way, off by default
};

// Reads [plant] over the defaults in `out` (parseConfig calls it). Throws ConfigError naming the key. The delay's
// bound depends on loop.rate_hz, so it is checked across sections (arm_config/src/config/validate.cpp).
void readPlant(TableReader plant, PlantConfig& out);

}  // namespace arm
