#include "plant_config.hpp"

#include <limits>
#include <string>

#include "arm_config/table_reader.hpp"

namespace arm {
namespace {

// How the simulated arm differs from [dynamics]. These keys sit in [plant] itself.
void readDeviations(TableReader& plant, PlantDeviations& out) {
  plant.number("payload_kg", out.payload_kg, kNonNegative);
  plant.number("actuation_delay_us", out.actuation_delay_us, kNonNegative);
  plant.integer("encoder_counts_per_turn", out.encoder_counts_per_turn, 0, 1 << 30);
  plant.number("position_noise_rad", out.position_noise_rad, kNonNegative);
  plant.number("velocity_noise_rad_s", out.velocity_noise_rad_s, kNonNegative);
  plant.integer("noise_seed", out.noise_seed, 0, std::numeric_limits<int>::max());
}

// [plant.can]: arm-plant --can, emulating the motor drivers.
void readDriveEmulator(TableReader emulator, DriveEmulatorConfig& out) {
  emulator.number("heartbeat_rate_hz", out.heartbeat_rate_hz, kPositive);
  emulator.number("encoder_rate_hz", out.encoder_rate_hz, kPositive);
  emulator.number("watchdog_timeout_ms", out.watchdog_timeout_ms, kPositive);
  emulator.integer("torques_msg_rate_ms", out.torques_msg_rate_ms, 0, kMaxTorquesMsgRate_ms);
  emulator.number("vel_limit_share", out.vel_limit_share, kPositive);
  emulator.number("vel_limit_tolerance", out.vel_limit_tolerance, kNonNegative);
  if (out.vel_limit_tolerance != 0.0 && out.vel_limit_tolerance < 1.0) {
    throw ConfigError("config key '" + emulator.name("vel_limit_tolerance") + "': " +
                      std::to_string(out.vel_limit_tolerance) + "; expected 0 (off) or at least 1");
  }
  if (out.vel_limit_tolerance != 0.0 && !(out.vel_limit_share * out.vel_limit_tolerance > 1.0)) {
    throw ConfigError("config keys '" + emulator.name("vel_limit_share") + "' x '" + emulator.name("vel_limit_tolerance") +
                      "': " + std::to_string(out.vel_limit_share * out.vel_limit_tolerance) +
                      "; the drives' overspeed error must lie above arm.joint_velocity_limit_rad_s (a product above 1), "
                      "or the drives trip before the controller's joint_velocity reflex");
  }
  emulator.number("mit_timeout_ms", out.mit_timeout_ms, kNonNegative);
  emulator.integer("mit_reply_dlc", out.mit_reply_dlc, 6, 8);
  if (out.mit_reply_dlc == 7) {
    throw ConfigError("config key '" + emulator.name("mit_reply_dlc") + "': 7; expected 6 or 8");
  }
  emulator.rejectUnknownKeys();
}

// [plant.obstacle]: a simulated wall, so that a user can see the collision reflex (docs/safety.md).
void readObstacle(TableReader obstacle, WallObstacleConfig& out) {
  obstacle.flag("enabled", out.enabled);
  obstacle.numbers("point_m", out.point_m.data(), 2, kFinite);
  obstacle.numbers("normal", out.normal.data(), 2, kFinite);
  obstacle.number("stiffness_N_m", out.stiffness_N_m, kNonNegative);
  obstacle.number("damping_N_s_m", out.damping_N_s_m, kNonNegative);
  obstacle.rejectUnknownKeys();
  if (out.normal.norm() == 0.0) {
    throw ConfigError("config key '" + obstacle.name("normal") + "': [0.0, 0.0]; expected a direction out of the wall");
  }
}

}  // namespace

void readPlant(TableReader plant, PlantConfig& out) {
  plant.moved("model", "dynamics.model");
  plant.moved("gravity_m_s2", "dynamics.gravity_m_s2");
  for (const char* key : {"link2_mass_kg", "link3_mass_kg", "end_mass_kg", "damping"}) {
    plant.moved(key, std::string("dynamics.seed.") + key);
  }
  plant.joints("initial_position_rad", out.initial_position_rad, kFinite);
  plant.joints("torque_limit_Nm", out.torque_limit_Nm, kPositive);
  plant.number("command_timeout_ms", out.command_timeout_ms, kPositive);
  plant.number("lockstep_resend_ms", out.lockstep_resend_ms, kPositive);
  plant.number("status_rate_hz", out.status_rate_hz, kPositive);
  readDeviations(plant, out.deviations);
  readDriveEmulator(plant.section("can"), out.can);
  readObstacle(plant.section("obstacle"), out.obstacle);
  plant.rejectUnknownKeys();
}

}  // namespace arm
