#pragma once
// The options every process shares (--config, --set, --lcm-url, --channel-prefix, --log-level, --realtime or
// --realtime-mode, with --rt-priority and --cpu), and the config they resolve to. Without CLI11: it costs seconds in every file that
// includes it, and only the files that parse a command line need it (process_cli.hpp).
#include <optional>
#include <string>
#include <vector>

#include "arm_config/config.hpp"

namespace arm {

struct CommonOptions {
  std::string config_path;
  std::vector<std::string> overrides;
  std::optional<std::string> lcm_url;
  std::optional<std::string> channel_prefix;
  std::string log_level = "info";
  bool realtime = false;                     // --realtime: realtime.mode "on"; over --realtime-mode
  std::optional<std::string> realtime_mode;  // --realtime-mode: auto, on or off
  std::optional<int> rt_priority;
  std::optional<int> cpu;
};

// The config file (or the built-in defaults, which config/arm.toml repeats), then --set, then flags.
SystemConfig resolveConfig(const CommonOptions& options);

}  // namespace arm
