#pragma once
// armctl doctor's look at real time as it is in force: the scheduling policy and priority of every thread of the
// arm's processes running on this machine, and the kernel's throttle on real-time threads (sched_rt_runtime_us),
// which keeps a runaway SCHED_FIFO loop from starving the machine. Readings are plain data, as in doctor_checks.hpp.
#include <optional>
#include <string>
#include <vector>

#include "arm_loop/realtime.hpp"
#include "doctor_checks.hpp"

namespace arm::doctor {

struct ThreadReading {
  int tid = 0;
  std::string name;  // its comm
  int policy = 0;    // SCHED_OTHER, SCHED_FIFO, ...
  int priority = 0;  // the real-time priority, 0 for normal scheduling
};

struct ProcessThreads {
  int pid = 0;
  std::string program;  // arm-plant, arm-controller or arm-bridge
  std::vector<ThreadReading> threads;  // the main thread (tid == pid) first
  std::optional<RealtimeMode> asked;   // its realtime.mode (command line and config); nullopt: unknown
};

struct RtThrottle {
  std::optional<long> runtime_us;  // /proc/sys/kernel/sched_rt_runtime_us; -1: no throttle
  std::optional<long> period_us;   // /proc/sys/kernel/sched_rt_period_us
};

// The policy and real-time priority from the text of /proc/PID/task/TID/stat (fields 41 and 40, counted past the
// comm in parentheses, which may itself hold spaces and parentheses). nullopt when the text is not such a line.
std::optional<ThreadReading> parseThreadStat(const std::string& stat);
const char* policyName(int policy);  // "SCHED_FIFO", ...

// From the live machine.
std::vector<ProcessThreads> readArmProcesses();
ProcessThreads readProcessThreads(int pid, const std::string& program);
RtThrottle readRtThrottle();

// A warning without a throttle (-1) or with no time at all (0); ok with the share it leaves real-time threads.
Check checkRtThrottle(const RtThrottle& throttle);
// One check a process: its threads' policies by name. A warning when its loop (the main thread) is not SCHED_FIFO
// (naming the refusal when its config asks for real time), when LCM's receive thread is not real time beside a
// real-time loop, and when a helper thread (log-writer, can-log, key-watch) is: it would compete with the loop.
std::vector<Check> checkArmThreads(const std::vector<ProcessThreads>& processes);

}  // namespace arm::doctor
