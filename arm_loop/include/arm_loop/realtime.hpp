#pragma once
// Opt-in real-time set-up of a process (--realtime, [realtime] in the config): lock memory (mlockall),
// SCHED_FIFO at a priority, and optionally pin to one CPU. Done once, on the loop's thread, before the
// loop and before LCM starts its thread (which inherits the policy). A missing permission is an error
// that names the capability or the limit to raise; the process never silently runs without.
#include <stdexcept>
#include <string>

namespace arm {

struct RealtimeConfig {
  bool enabled = false;
  int priority = 80;  // SCHED_FIFO priority, 1..99
  int cpu = -1;       // pin to this CPU; -1: no pinning
};

// Exit status 2, with the message.
class RealtimeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Applies the config to the calling thread (nothing when not enabled). Returns a line for the log.
// Throws RealtimeError with an actionable message.
std::string applyRealtime(const RealtimeConfig& config);

}  // namespace arm
