#include "arm_loop/realtime.hpp"

#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>

#include <cerrno>
#include <cstring>

namespace arm {
namespace {

std::string limitText(int resource) {
  rlimit limit{};
  if (getrlimit(resource, &limit) != 0) return "unknown";
  if (limit.rlim_cur == RLIM_INFINITY) return "unlimited";
  return std::to_string(limit.rlim_cur);
}

void lockMemory() {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) return;
  const int error = errno;
  throw RealtimeError(std::string("--realtime: mlockall(MCL_CURRENT | MCL_FUTURE) failed: ") + std::strerror(error) +
                      ". Locking memory needs CAP_IPC_LOCK or a large enough RLIMIT_MEMLOCK (now " +
                      limitText(RLIMIT_MEMLOCK) + " bytes): raise it with `ulimit -l unlimited`, or in "
                      "/etc/security/limits.conf `@realtime - memlock unlimited`, or run without --realtime");
}

void setFifo(int priority) {
  sched_param param{};
  param.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO, &param) == 0) return;
  const int error = errno;
  throw RealtimeError(std::string("--realtime: SCHED_FIFO at priority ") + std::to_string(priority) +
                      " refused: " + std::strerror(error) + ". It needs CAP_SYS_NICE or RLIMIT_RTPRIO >= " +
                      std::to_string(priority) + " (now " + limitText(RLIMIT_RTPRIO) +
                      "): raise it with `ulimit -r " + std::to_string(priority) +
                      "`, or in /etc/security/limits.conf `@realtime - rtprio " + std::to_string(priority) +
                      "` (and log in again), or lower realtime.priority, or run without --realtime");
}

void pinToCpu(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(static_cast<size_t>(cpu), &set);
  if (sched_setaffinity(0, sizeof set, &set) == 0) return;
  const int error = errno;
  throw RealtimeError(std::string("--realtime: pinning to CPU ") + std::to_string(cpu) + " failed: " +
                      std::strerror(error) + ". Pick a CPU this process may use (see `nproc` and `taskset -p $$`), "
                      "or set realtime.cpu = -1");
}

}  // namespace

std::string applyRealtime(const RealtimeConfig& config) {
  if (!config.enabled) return "real time: off (normal scheduling; --realtime opts in)";
  lockMemory();
  setFifo(config.priority);
  if (config.cpu >= 0) pinToCpu(config.cpu);
  return "real time: memory locked, SCHED_FIFO priority " + std::to_string(config.priority) +
         (config.cpu >= 0 ? ", pinned to CPU " + std::to_string(config.cpu) : std::string(", not pinned"));
}

}  // namespace arm
