#include <sched.h>

#include "config/sections.hpp"

namespace arm {

void readRealtime(TableReader realtime, RealtimeConfig& out) {
  realtime.flag("enabled", out.enabled);
  realtime.integer("priority", out.priority, 1, 99);
  realtime.integer("cpu", out.cpu, -1, CPU_SETSIZE - 1);
  realtime.rejectUnknownKeys();
}

}  // namespace arm
