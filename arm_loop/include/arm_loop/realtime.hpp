#pragma once
// Real-time set-up of a process ([realtime] mode in the config, --realtime): lock memory (mlockall),
// SCHED_FIFO at a priority, and optionally pin to one CPU. Done once, on the loop's thread, before the
// loop and before LCM starts its thread (which inherits the policy). Three modes:
// - On (--realtime): a missing permission is an error that names the capability or the limit to raise.
// - Auto: what the machine allows is set up; what it refuses is said in one warning that names the fix, and the
//   process runs on with normal scheduling.
// - Off: normal scheduling.
#include <optional>
#include <stdexcept>
#include <string>

namespace arm {

enum class RealtimeMode { Off, Auto, On };

struct RealtimeConfig {
  // Off when the key is absent: the built-in defaults are config/arm.toml's (the lecture's demo), and a lockstep
  // plant under SCHED_FIFO would take a whole core. Deployments and the physical arm ask for Auto.
  RealtimeMode mode = RealtimeMode::Off;
  int priority = 80;  // SCHED_FIFO priority, 1..99
  int cpu = -1;       // pin to this CPU; -1: no pinning
  // One process's own CPU over `cpu` (-1: `cpu`), so that one file pins the plant (or the bridge) and the
  // controller of one host apart: each with its LCM thread on a CPU of its own, they do not wait on each other.
  int plant_cpu = -1;
  int controller_cpu = -1;
  int bridge_cpu = -1;

  bool wanted() const { return mode != RealtimeMode::Off; }
  // The config for one program (arm-plant, arm-controller, arm-bridge; any other: as it is), its CPU resolved.
  RealtimeConfig forProcess(const std::string& program) const;
};

const char* toString(RealtimeMode mode);  // "off", "auto", "on"
std::optional<RealtimeMode> parseRealtimeMode(const std::string& text);  // the inverse; nullopt for another word

// Exit status 2, with the message.
class RealtimeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What applyRealtime set up, in words for the log: one line, a warning when Auto was refused any part.
struct RealtimeOutcome {
  bool fifo = false;           // the calling thread runs under SCHED_FIFO
  bool memory_locked = false;  // mlockall succeeded
  bool pinned = false;         // pinned to config.cpu
  bool warning = false;        // Auto was refused something it asked for
  std::string line;
};

// Applies the config to the calling thread (nothing when Off). Throws RealtimeError in mode On when refused.
RealtimeOutcome applyRealtime(const RealtimeConfig& config);
// The outcome's line, as "PROGRAM: line", at info, or at warn when Auto fell back.
void logRealtime(const std::string& program, const RealtimeOutcome& outcome);

}  // namespace arm
