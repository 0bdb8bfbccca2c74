#pragma once
// The command line every process shares: --config, --set, --lcm-url, --channel-prefix, --log-level,
// and --realtime or --realtime-mode, with --rt-priority and --cpu.
// Flags override the file. Errors in either end the process with status 2 and a message naming the
// flag or key.
#include <CLI/CLI.hpp>

#include <functional>

#include "arm_config/common_options.hpp"

namespace arm {

inline constexpr int kExitUsage = 2;

void addCommonOptions(CLI::App& app, CommonOptions& options);

// Parses the command line and runs `body`, mapping usage and config errors to exit status 2 and
// a refused --realtime to 2 as well, and any other escaping error to 1, each with a one-line message.
int runProcess(CLI::App& app, int argc, char** argv, const std::function<int()>& body);

}  // namespace arm
