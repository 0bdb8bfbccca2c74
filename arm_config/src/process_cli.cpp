#include "arm_config/process_cli.hpp"

#include <cstdlib>
#include <iostream>
#include <sstream>

#include "arm_config/key_credentials.hpp"
#include "arm_loop/journal_stream.hpp"
#include "arm_loop/logging.hpp"

namespace arm {

void addCommonOptions(CLI::App& app, CommonOptions& options) {
  app.add_option("--config", options.config_path, "TOML config file (default: built-in defaults, as in config/arm.toml)")
      ->check(CLI::ExistingFile);
  app.add_option("--set", options.overrides, "Override one config key, TOML syntax, e.g. --set loop.rate_hz=500")
      ->take_all();
  app.add_option("--lcm-url", options.lcm_url, "LCM URL (default: LCM's own, host-local with ttl=0)");
  app.add_option("--channel-prefix", options.channel_prefix, "Prefix for every LCM channel name");
  app.add_option("--log-level", options.log_level, "trace, debug, info, warn, error, critical or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  app.add_flag("--realtime", options.realtime,
               "Real time required (realtime.mode = \"on\"): lock memory, SCHED_FIFO (realtime.priority), pin to "
               "realtime.cpu; exit 2 if refused. \"auto\" in the config falls back with a warning instead");
  app.add_option("--realtime-mode", options.realtime_mode,
                 "realtime.mode: auto (real time where allowed, else a warning), on (as --realtime) or off")
      ->check(CLI::IsMember({"auto", "on", "off"}))
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);  // ARM_ARGS after a unit's own: the last one counts
  app.add_option("--rt-priority", options.rt_priority, "SCHED_FIFO priority (realtime.priority, 1-99)")
      ->check(CLI::Range(1, 99));
  app.add_option("--cpu", options.cpu, "Pin the loop to this CPU under real time (realtime.cpu; -1: no pinning)")
      ->check(CLI::Range(-1, 1023));
}

SystemConfig resolveConfig(const CommonOptions& options) {
  SystemConfig config = options.config_path.empty() ? parseConfig("", "<defaults>", options.overrides)
                                                    : loadConfigFile(options.config_path, options.overrides);
  // Under systemd, a key given by LoadCredential= (a unit's drop-in) where the config names none.
  useKeyCredentials(config.security, std::getenv("CREDENTIALS_DIRECTORY"));
  if (options.lcm_url) config.lcm.url = *options.lcm_url;
  if (options.channel_prefix) {
    checkChannelPrefix(*options.channel_prefix, "--channel-prefix");
    config.lcm.channel_prefix = *options.channel_prefix;
  }
  if (options.realtime_mode) {  // CLI11 accepts only the three words
    config.realtime.mode = parseRealtimeMode(*options.realtime_mode).value_or(RealtimeMode::Off);
  }
  if (options.realtime) config.realtime.mode = RealtimeMode::On;
  if (options.rt_priority) config.realtime.priority = *options.rt_priority;
  if (options.cpu) {  // this process's own CPU, over the file's for every process
    config.realtime.cpu = *options.cpu;
    config.realtime.plant_cpu = config.realtime.controller_cpu = config.realtime.bridge_cpu = -1;
  }
  return config;
}

namespace {

// What stops a process, on stderr: each line into the journal as an error (journal_stream.hpp), as its log lines
// are at their levels, when stderr is the journal.
void printFatal(const std::string& text) {
  const bool to_journal = isJournalStream(std::getenv("JOURNAL_STREAM"), 2);
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) std::cerr << (to_journal ? "<3>" : "") << line << "\n";
}

}  // namespace

int runProcess(CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::ostringstream why;
    app.exit(e, std::cout, why);
    printFatal(why.str());
    return kExitUsage;
  }
  setupStartupLogging(app.get_name());
  const auto fatal = [&app](const std::exception& e) { printFatal(app.get_name() + ": " + e.what()); };
  try {
    return body();
  } catch (const RealtimeError& e) {
    fatal(e);
    return kExitUsage;
  } catch (const ConfigError& e) {
    fatal(e);
    return kExitUsage;
  } catch (const std::invalid_argument& e) {
    fatal(e);
    return kExitUsage;
  } catch (const std::exception& e) {
    fatal(e);
    return 1;
  }
}

}  // namespace arm
