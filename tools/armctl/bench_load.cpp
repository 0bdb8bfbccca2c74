#include "bench_load.hpp"

#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace arm::armctl::bench {
namespace {

// In the child of a process that may hold threads: system calls only, then spin.
[[noreturn]] void spin(pid_t parent) {
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != parent) _exit(0);  // the parent died before PR_SET_PDEATHSIG took hold
  sched_param normal{};
  sched_setscheduler(0, SCHED_OTHER, &normal);  // armctl may run under SCHED_FIFO (--realtime): not the load
  setpriority(PRIO_PROCESS, 0, 0);
  cpu_set_t every;
  CPU_ZERO(&every);
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) CPU_SET(static_cast<size_t>(cpu), &every);
  sched_setaffinity(0, sizeof every, &every);
  prctl(PR_SET_NAME, "bench-load");  // last: once named it runs as the load it is
  for (volatile unsigned long n = 0;; n = n + 1) {
  }
}

}  // namespace

BusyLoad::BusyLoad(int processes) {
  const pid_t parent = getpid();
  for (int i = 0; i < processes; ++i) {
    const pid_t pid = fork();
    if (pid == 0) spin(parent);
    if (pid < 0) {
      const int error = errno;
      stop();
      throw std::runtime_error(std::string("armctl bench --load: fork failed: ") + std::strerror(error));
    }
    pids_.push_back(pid);
  }
}

BusyLoad::~BusyLoad() { stop(); }

void BusyLoad::stop() {
  for (const pid_t pid : pids_) kill(pid, SIGKILL);
  for (const pid_t pid : pids_) {
    while (waitpid(pid, nullptr, 0) < 0 && errno == EINTR) {
    }
  }
  pids_.clear();
}

}  // namespace arm::armctl::bench
