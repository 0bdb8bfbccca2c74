#pragma once
// What every armctl command that talks to the running arm starts with, in this order: the config its flags
// resolve to; SIGINT and SIGTERM caught, for a command that acts on Ctrl-C (before LCM and the key watcher start
// their threads, so that these inherit the blocked mask); the bus on the config's URL, signing and checking with
// its key; the arm's channels; and a listener on them.
#include <optional>
#include <string>

#include "arm_listener/arm_listener.hpp"
#include "arm_config/config.hpp"
#include "arm_lcm/channels.hpp"
#include "arm_lcm/lcm_bus.hpp"
#include "arm_loop/signals.hpp"
#include "armctl.hpp"

namespace arm::armctl {

struct ArmSession {
  // Exit: Ctrl-C ends armctl at once, as by default. Catch: the command reads it from signals().
  enum class CtrlC { Exit, Catch };

  // Throws ConfigError for flags or a config that do not resolve, and what LcmBus and authenticateBus() throw.
  ArmSession(const Options& options, CtrlC ctrl_c);

  StopSignals& signals() { return stop_signals.value(); }  // CtrlC::Catch only: throws otherwise

  const SystemConfig config;
  std::optional<StopSignals> stop_signals;
  LcmBus bus;
  const std::string authentication;  // what authenticateBus() made of the key: signed, or why not
  const Channels channels;
  ArmListener listener;
};

}  // namespace arm::armctl
