#include "doctor_threads.hpp"

#include <dirent.h>
#include <fmt/format.h>
#include <sched.h>

#include <algorithm>
#include <array>
#include <sstream>

#include "arm_loop/thread_roles.hpp"
#include "doctor_process_config.hpp"
#include "proc_files.hpp"

namespace arm::doctor {
namespace {

std::vector<int> numericEntries(const std::string& folder) {
  std::vector<int> ids;
  DIR* dir = ::opendir(folder.c_str());
  if (dir == nullptr) return ids;
  while (const dirent* entry = ::readdir(dir)) {
    const std::string name = entry->d_name;
    if (!name.empty() && std::all_of(name.begin(), name.end(), [](char c) { return c >= '0' && c <= '9'; })) {
      ids.push_back(std::stoi(name));
    }
  }
  ::closedir(dir);
  std::sort(ids.begin(), ids.end());
  return ids;
}

std::string withoutLineEnd(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

constexpr std::array<const char*, 3> kArmPrograms{"arm-plant", "arm-controller", "arm-bridge"};

bool realTime(const ThreadReading& t) { return t.policy == SCHED_FIFO || t.policy == SCHED_RR; }

std::string describe(const ThreadReading& t) {
  if (t.policy == SCHED_OTHER) return fmt::format("{} {} {}", t.tid, t.name, policyName(t.policy));
  return fmt::format("{} {} {} {}", t.tid, t.name, policyName(t.policy), t.priority);
}

// The helper threads (thread_roles.hpp) that must never run real time.
bool isHelper(const std::string& name) {
  for (const char* helper : {"log-writer", "can-log", "key-watch"}) {
    if (name == helper) return true;
  }
  return false;
}

Check checkProcessThreads(const ProcessThreads& p) {
  Check c{fmt::format("{} threads", p.program), Level::Ok, "", {}};
  std::string list;
  for (const ThreadReading& t : p.threads) list += (list.empty() ? std::string() : std::string(", ")) + describe(t);
  const std::string asked = p.asked ? fmt::format("realtime.mode {}", toString(*p.asked)) : "realtime.mode unknown";
  c.detail =
      fmt::format("pid {} ({}): {}", p.pid, asked, list.empty() ? std::string("no threads could be read") : list);
  const bool loop_real_time = !p.threads.empty() && p.threads.front().tid == p.pid && realTime(p.threads.front());
  std::vector<std::string> problems;
  if (!loop_real_time) {
    if (p.asked && *p.asked != RealtimeMode::Off) {
      problems.push_back(fmt::format("its config asks for real time ({}), yet its loop runs at normal scheduling: "
                                     "the machine refused it, and its log's warning at start says what", asked));
      c.fix = {"LimitRTPRIO=90 and LimitMEMLOCK=infinity in its systemd unit (deploy/systemd), or `ulimit -r 90 -l "
               "unlimited` in the shell that starts it, or CAP_SYS_NICE; then restart it"};
    } else {
      problems.push_back("its loop runs at normal scheduling, so other work on this machine delays its ticks");
      c.fix = {fmt::format("{} --realtime ...   # required: exits 2 if refused", p.program),
               "or realtime.mode = \"auto\" in its [realtime] config: real time where the machine allows it"};
    }
  }
  for (const ThreadReading& t : p.threads) {
    if (loop_real_time && t.name == kLcmThreadName && !realTime(t)) {
      problems.push_back(fmt::format("LCM's receive thread {} runs at normal scheduling beside a real-time loop: "
                                     "it started before the policy was set, and delays every message", t.tid));
    }
    if (isHelper(t.name) && realTime(t)) {
      problems.push_back(fmt::format("{} ({}) runs real time: it competes with the loop", t.name, t.tid));
    }
  }
  if (!problems.empty()) {
    c.level = Level::Warn;
    for (const std::string& problem : problems) c.detail += "; " + problem;
  }
  return c;
}

}  // namespace

std::optional<ThreadReading> parseThreadStat(const std::string& stat) {
  const size_t open = stat.find('(');
  const size_t close = stat.rfind(')');
  if (open == std::string::npos || close == std::string::npos || close < open) return std::nullopt;
  ThreadReading t;
  try {
    t.tid = std::stoi(stat.substr(0, open));
  } catch (const std::exception&) {
    return std::nullopt;
  }
  t.name = stat.substr(open + 1, close - open - 1);
  // After the comm come the fields from 3 (state) on: rt_priority is field 40, policy field 41.
  std::istringstream rest(stat.substr(close + 1));
  std::vector<std::string> fields;
  for (std::string field; rest >> field;) fields.push_back(field);
  constexpr size_t kPriority = 40 - 3;
  constexpr size_t kPolicy = 41 - 3;
  if (fields.size() <= kPolicy) return std::nullopt;
  try {
    t.priority = std::stoi(fields[kPriority]);
    t.policy = std::stoi(fields[kPolicy]);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  return t;
}

const char* policyName(int policy) {
  switch (policy) {
    case SCHED_OTHER: return "SCHED_OTHER";
    case SCHED_FIFO: return "SCHED_FIFO";
    case SCHED_RR: return "SCHED_RR";
    case SCHED_BATCH: return "SCHED_BATCH";
    case SCHED_IDLE: return "SCHED_IDLE";
    default: return "an unknown policy";
  }
}

ProcessThreads readProcessThreads(int pid, const std::string& program) {
  ProcessThreads p{pid, program, {}};
  const std::string tasks = "/proc/" + std::to_string(pid) + "/task";
  for (const int tid : numericEntries(tasks)) {
    const auto stat = readFile(tasks + "/" + std::to_string(tid) + "/stat");
    if (!stat) continue;  // the thread ended meanwhile
    if (auto t = parseThreadStat(*stat)) p.threads.push_back(*t);
  }
  std::stable_partition(p.threads.begin(), p.threads.end(), [pid](const ThreadReading& t) { return t.tid == pid; });
  return p;
}

std::vector<ProcessThreads> readArmProcesses() {
  std::vector<ProcessThreads> found;
  for (const int pid : numericEntries("/proc")) {
    const std::string comm = withoutLineEnd(readFile("/proc/" + std::to_string(pid) + "/comm").value_or(""));
    if (std::find(kArmPrograms.begin(), kArmPrograms.end(), comm) != kArmPrograms.end()) {
      found.push_back(readProcessThreads(pid, comm));
      found.back().asked = readAskedRealtime(pid);
    }
  }
  return found;
}

RtThrottle readRtThrottle() {
  return {readLong("/proc/sys/kernel/sched_rt_runtime_us"), readLong("/proc/sys/kernel/sched_rt_period_us")};
}

Check checkRtThrottle(const RtThrottle& throttle) {
  Check c{"real-time throttle", Level::Ok, "", {}};
  if (!throttle.runtime_us) {
    c.level = Level::Skip;
    c.detail = "/proc/sys/kernel/sched_rt_runtime_us cannot be read";
  } else if (*throttle.runtime_us < 0) {
    c.level = Level::Warn;
    c.detail = "sched_rt_runtime_us is -1: real-time threads may take every CPU cycle, so a runaway SCHED_FIFO loop "
               "can starve the machine, its shell and its network";
    c.fix = {"sudo sysctl -w kernel.sched_rt_runtime_us=950000   # the kernel's default: 95 % of each period"};
  } else if (*throttle.runtime_us == 0) {
    c.level = Level::Warn;
    c.detail = "sched_rt_runtime_us is 0: real-time threads get no CPU time, SCHED_FIFO loops cannot run";
    c.fix = {"sudo sysctl -w kernel.sched_rt_runtime_us=950000"};
  } else {
    const long period = throttle.period_us.value_or(1'000'000);
    c.detail = fmt::format("real-time threads get at most {} us of each {} us ({:.0f} %): a runaway one leaves the "
                           "rest to the machine", *throttle.runtime_us, period,
                           100.0 * static_cast<double>(*throttle.runtime_us) / static_cast<double>(period));
  }
  return c;
}

std::vector<Check> checkArmThreads(const std::vector<ProcessThreads>& processes) {
  std::vector<Check> checks;
  if (processes.empty()) {
    checks.push_back({"arm threads", Level::Skip, "no arm-plant, arm-controller or arm-bridge runs on this machine", {}});
    return checks;
  }
  for (const ProcessThreads& p : processes) checks.push_back(checkProcessThreads(p));
  return checks;
}

}  // namespace arm::doctor
