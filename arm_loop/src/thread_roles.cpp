#include "arm_loop/thread_roles.hpp"

#include <dirent.h>
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstring>
#include <fstream>
#include <string>

namespace arm {
namespace {

constexpr size_t kMaxNameLength = 15;  // TASK_COMM_LEN - 1

std::string cut(const char* name) { return std::string(name).substr(0, kMaxNameLength); }

}  // namespace

void nameThisThread(const char* name) { pthread_setname_np(pthread_self(), cut(name).c_str()); }

void becomeHelperThread(const char* name) {
  nameThisThread(name);
  sched_param normal{};
  normal.sched_priority = 0;
  pthread_setschedparam(pthread_self(), SCHED_OTHER, &normal);
  setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), 0);
  // Off the loop's pinned CPU: the kernel keeps only the CPUs of the process's cpuset.
  cpu_set_t every;
  CPU_ZERO(&every);
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) CPU_SET(static_cast<size_t>(cpu), &every);
  pthread_setaffinity_np(pthread_self(), sizeof every, &every);
}

std::set<int> threadIds() {
  std::set<int> ids;
  DIR* dir = opendir("/proc/self/task");
  if (dir == nullptr) return ids;
  while (const dirent* entry = readdir(dir)) {
    if (entry->d_name[0] >= '0' && entry->d_name[0] <= '9') ids.insert(std::atoi(entry->d_name));
  }
  closedir(dir);
  return ids;
}

int nameThreadsStartedSince(const std::set<int>& before, const char* name) {
  int named = 0;
  for (const int tid : threadIds()) {
    if (before.count(tid) != 0) continue;
    std::ofstream comm("/proc/self/task/" + std::to_string(tid) + "/comm");
    comm << cut(name);
    if (comm.flush()) ++named;
  }
  return named;
}

}  // namespace arm
