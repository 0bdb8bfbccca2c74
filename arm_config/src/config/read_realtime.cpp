#include <sched.h>

#include "config/sections.hpp"

namespace arm {

void readRealtime(TableReader realtime, RealtimeConfig& out) {
  // `enabled` was a flag: true meant what "on" means now (refused: exit 2), false "off".
  if (realtime.renamed("mode", "enabled") == "enabled") {
    bool enabled = false;
    realtime.flag("enabled", enabled);
    out.mode = enabled ? RealtimeMode::On : RealtimeMode::Off;
  } else {
    realtime.choice<RealtimeMode>("mode", out.mode,
                                  {{"auto", RealtimeMode::Auto}, {"on", RealtimeMode::On}, {"off", RealtimeMode::Off}});
  }
  realtime.integer("priority", out.priority, 1, 99);
  realtime.integer("cpu", out.cpu, -1, CPU_SETSIZE - 1);
  realtime.integer("plant_cpu", out.plant_cpu, -1, CPU_SETSIZE - 1);
  realtime.integer("controller_cpu", out.controller_cpu, -1, CPU_SETSIZE - 1);
  realtime.integer("bridge_cpu", out.bridge_cpu, -1, CPU_SETSIZE - 1);
  realtime.rejectUnknownKeys();
}

}  // namespace arm
