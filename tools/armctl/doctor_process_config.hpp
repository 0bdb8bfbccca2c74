#pragma once
// armctl doctor: what a running arm process asked of real time, read back from its command line (--config,
// --set, --realtime, --realtime-mode) and the config file it names, as the process itself resolved them.
#include <optional>
#include <string>
#include <vector>

#include "arm_loop/realtime.hpp"

namespace arm::doctor {

// argv as the process got it (argv[0] first); cwd: its working folder, for a relative --config. nullopt when
// the config cannot be read (moved or changed since it started).
std::optional<RealtimeMode> askedRealtime(const std::vector<std::string>& argv, const std::string& cwd);
// From /proc/PID/cmdline and /proc/PID/cwd.
std::optional<RealtimeMode> readAskedRealtime(int pid);

}  // namespace arm::doctor
