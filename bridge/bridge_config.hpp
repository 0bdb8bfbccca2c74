#pragma once
// [bridge]: arm-bridge's timeouts and rates, and their reader. SystemConfig (arm_config/config.hpp) holds one;
// config/arm.toml gives the defaults and docs/configuration.md each key.
namespace arm {

class TableReader;  // arm_config/table_reader.hpp

struct BridgeConfig {
  double command_timeout_ms = 50.0;    // no command for this long: zero torque
  double idle_timeout_ms = 250.0;      // no command for this long: every axis to IDLE
  double encoder_timeout_ms = 100.0;    // no encoder estimate from a node for this long: fault
  double heartbeat_timeout_ms = 500.0;  // no heartbeat from a node for this long: fault (5 at 10 Hz)
  double startup_timeout_ms = 2000.0;  // every axis must reach closed loop within this
  double status_rate_hz = 10.0;
  // Drives that only answer (MIT): a round of commands goes out once the controller has answered the last state,
  // a period after the round before at the earliest; if its answer is this late past the period, the drives are
  // polled with the command they had, so that their feedback never stops.
  double answer_wait_ms = 1.0;
};

// Reads [bridge] over the defaults in `out` (parseConfig calls it). Throws ConfigError naming the key.
void readBridge(TableReader bridge, BridgeConfig& out);

}  // namespace arm
