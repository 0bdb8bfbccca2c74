#include "arm_loop/realtime.hpp"

#include <linux/capability.h>
#include <sched.h>
#include <spdlog/spdlog.h>
#include <sys/mman.h>
#include <sys/resource.h>

#include <cerrno>
#include <cstring>
#include <fstream>

namespace arm {
namespace {

std::string limitText(int resource) {
  rlimit limit{};
  if (getrlimit(resource, &limit) != 0) return "unknown";
  if (limit.rlim_cur == RLIM_INFINITY) return "unlimited";
  return std::to_string(limit.rlim_cur);
}

// Whether the process holds a capability in its effective set (CapEff in /proc/self/status).
bool holdsCapability(int bit) {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("CapEff:", 0) == 0) return ((std::stoull(line.substr(7), nullptr, 16) >> bit) & 1U) != 0;
  }
  return false;
}

std::string capabilityText(const char* name, int bit) {
  return holdsCapability(bit) ? std::string(name) + " held, yet refused (a container's or cgroup's real-time limit?)"
                              : std::string(name) + " missing";
}

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitizerShadow = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
constexpr bool kSanitizerShadow = true;
#else
constexpr bool kSanitizerShadow = false;
#endif
#else
constexpr bool kSanitizerShadow = false;
#endif

// Each step returns the system's reason when refused, "" when done.
std::string lockMemory() {
  // A sanitizer maps terabytes of shadow memory: locking it would fill the machine's RAM.
  if (kSanitizerShadow) return "not in a sanitizer build, whose shadow memory it would lock";
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) return "";
  return std::strerror(errno);
}

std::string setFifo(int priority) {
  sched_param param{};
  param.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO, &param) == 0) return "";
  return std::strerror(errno);
}

std::string pinToCpu(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(static_cast<size_t>(cpu), &set);
  if (sched_setaffinity(0, sizeof set, &set) == 0) return "";
  return std::strerror(errno);
}

std::string pinningText(const RealtimeConfig& config, bool pinned) {
  if (config.cpu < 0) return "not pinned";
  return pinned ? "pinned to CPU " + std::to_string(config.cpu) : "not pinned";
}

// Mode On: every refusal stops the process, with what to raise.
RealtimeOutcome applyRequired(const RealtimeConfig& config) {
  if (const std::string error = lockMemory(); !error.empty()) {
    throw RealtimeError("--realtime: mlockall(MCL_CURRENT | MCL_FUTURE) failed: " + error +
                        ". Locking memory needs CAP_IPC_LOCK or a large enough RLIMIT_MEMLOCK (now " +
                        limitText(RLIMIT_MEMLOCK) +
                        " bytes): raise it with `ulimit -l unlimited`, or in "
                        "/etc/security/limits.conf `@realtime - memlock unlimited`, or run without --realtime");
  }
  const std::string p = std::to_string(config.priority);
  if (const std::string error = setFifo(config.priority); !error.empty()) {
    throw RealtimeError("--realtime: SCHED_FIFO at priority " + p + " refused: " + error +
                        ". It needs CAP_SYS_NICE or RLIMIT_RTPRIO >= " + p + " (now " + limitText(RLIMIT_RTPRIO) +
                        "): raise it with `ulimit -r " + p + "`, or in /etc/security/limits.conf `@realtime - rtprio " +
                        p + "` (and log in again), or lower realtime.priority, or run without --realtime");
  }
  if (config.cpu >= 0) {
    if (const std::string error = pinToCpu(config.cpu); !error.empty()) {
      throw RealtimeError("--realtime: pinning to CPU " + std::to_string(config.cpu) + " failed: " + error +
                          ". Pick a CPU this process may use (see `nproc` and `taskset -p $$`), or set "
                          "realtime.cpu = -1");
    }
  }
  RealtimeOutcome out{true, true, config.cpu >= 0, false, ""};
  out.line = "real time: memory locked, SCHED_FIFO priority " + p + ", " + pinningText(config, out.pinned) +
             " (realtime.mode on)";
  return out;
}

// Mode Auto: what is allowed is set up, and one line says precisely what was not, and how to allow it.
RealtimeOutcome applyAllowed(const RealtimeConfig& config) {
  RealtimeOutcome out;
  const std::string p = std::to_string(config.priority);
  const std::string memlock_error = lockMemory();
  out.memory_locked = memlock_error.empty();
  const std::string fifo_error = setFifo(config.priority);
  out.fifo = fifo_error.empty();
  std::string pin_error;
  if (out.fifo && config.cpu >= 0) {  // pinning a normally scheduled loop would only keep it off an idle CPU
    pin_error = pinToCpu(config.cpu);
    out.pinned = pin_error.empty();
  }
  out.warning = !out.memory_locked || !out.fifo || !pin_error.empty();
  if (!out.warning) {
    out.line = "real time: memory locked, SCHED_FIFO priority " + p + ", " + pinningText(config, out.pinned) +
               " (realtime.mode auto)";
    return out;
  }
  std::string refused;
  std::string fixes;
  if (!out.fifo) {
    refused = "SCHED_FIFO at priority " + p + " refused (" + fifo_error + "; RLIMIT_RTPRIO is " +
              limitText(RLIMIT_RTPRIO) + ", " + capabilityText("CAP_SYS_NICE", CAP_SYS_NICE) + ")";
    fixes = "LimitRTPRIO=" + p + " in its systemd unit (deploy/systemd), `ulimit -r " + p +
            "` in the shell that starts it, or the capability (`setcap cap_sys_nice,cap_ipc_lock+ep` on the binary)";
  }
  if (!out.memory_locked) {
    refused += (refused.empty() ? "" : "; ") + std::string("mlockall refused (") + memlock_error +
               "; RLIMIT_MEMLOCK is " + limitText(RLIMIT_MEMLOCK) + " bytes, " +
               capabilityText("CAP_IPC_LOCK", CAP_IPC_LOCK) + ")";
    fixes += (fixes.empty() ? "" : "; and ") +
             std::string("LimitMEMLOCK=infinity in its unit, `ulimit -l unlimited`, or CAP_IPC_LOCK");
  }
  if (!pin_error.empty()) {
    refused += std::string(refused.empty() ? "" : "; ") + "pinning to CPU " + std::to_string(config.cpu) +
               " refused (" + pin_error + ")";
    fixes += (fixes.empty() ? "" : "; and ") +
             std::string(
                 "a CPU this process may use (`nproc`, `taskset -p $$`) in realtime.cpu or its own "
                 "realtime.plant_cpu, controller_cpu or bridge_cpu");
  }
  const std::string memory =
      out.memory_locked ? "memory locked" : "memory NOT locked: a page fault can still stall the loop";
  const std::string running =
      out.fifo
          ? "running under SCHED_FIFO priority " + p + ", " + pinningText(config, out.pinned) + ", " + memory
          : std::string("running on with normal scheduling (memory ") + (out.memory_locked ? "locked" : "not locked") +
                "): other work on this machine will delay its ticks";
  const char* extent = !out.fifo && !out.memory_locked ? "refused" : "only in part";
  out.line = std::string("real time (realtime.mode auto) ") + extent + ": " + refused + "; " + running +
             ". To allow it: " + fixes + "; or realtime.mode = \"off\" to ask for none";
  return out;
}

}  // namespace

const char* toString(RealtimeMode mode) {
  switch (mode) {
    case RealtimeMode::Off: return "off";
    case RealtimeMode::Auto: return "auto";
    case RealtimeMode::On: return "on";
  }
  return "?";
}

RealtimeConfig RealtimeConfig::forProcess(const std::string& program) const {
  RealtimeConfig out = *this;
  const int own = program == "arm-plant"        ? plant_cpu
                  : program == "arm-controller" ? controller_cpu
                  : program == "arm-bridge"     ? bridge_cpu
                                                : -1;
  if (own >= 0) out.cpu = own;
  return out;
}

std::optional<RealtimeMode> parseRealtimeMode(const std::string& text) {
  for (const RealtimeMode mode : {RealtimeMode::Off, RealtimeMode::Auto, RealtimeMode::On}) {
    if (text == toString(mode)) return mode;
  }
  return std::nullopt;
}

RealtimeOutcome applyRealtime(const RealtimeConfig& config) {
  switch (config.mode) {
    case RealtimeMode::On: return applyRequired(config);
    case RealtimeMode::Auto: return applyAllowed(config);
    case RealtimeMode::Off: break;
  }
  return {false, false, false, false,
          "real time: off (normal scheduling; realtime.mode = \"auto\" or --realtime asks for it)"};
}

void logRealtime(const std::string& program, const RealtimeOutcome& outcome) {
  if (outcome.warning) {
    spdlog::warn("{}: {}", program, outcome.line);
  } else {
    spdlog::info("{}: {}", program, outcome.line);
  }
}

}  // namespace arm
