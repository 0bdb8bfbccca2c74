#pragma once
// [controller]: arm-controller's settings, and their reader. SystemConfig (arm_config/config.hpp) holds one;
// config/arm.toml gives the defaults and docs/configuration.md each key.
#include "arm_math/motion_settings.hpp"
#include "reflex_settings.hpp"

namespace arm {

class TableReader;  // arm_config/table_reader.hpp

// The motion controller's settings (arm_math/motion_settings.hpp), and the node's around them.
struct ControllerConfig : MotionSettings {
  // The velocity loop must be stable with this many ticks of delay, or the controller refuses to start.
  int worst_case_delay_ticks = 0;
  bool allow_unstable = false;  // start anyway (experiments)
  double status_rate_hz = 20.0;
  double rejected_display_s = 1.0;  // how long mode reads "rejected" before showing the running mode again
  double state_timeout_ms = 50.0;   // no ARM_STATE for this long: fault, no commands until states come again
  ReflexSettings reflexes;          // [controller.reflexes]
};

// Reads [controller] over the defaults in `out` (parseConfig calls it). Throws ConfigError naming the key.
void readController(TableReader controller, ControllerConfig& out);

}  // namespace arm
