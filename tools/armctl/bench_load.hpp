#pragma once
// armctl bench --load N: N busy processes beside the stages that run the loop, as other work on a shared
// machine would be. Each is a forked child that spins at normal scheduling, whatever armctl runs at; they die
// with this object, and with armctl if it dies first (PR_SET_PDEATHSIG), so none is ever left behind.
#include <sys/types.h>

#include <vector>

namespace arm::armctl::bench {

class BusyLoad {
 public:
  explicit BusyLoad(int processes);  // throws std::runtime_error when fork fails (the ones started are stopped)
  ~BusyLoad();                       // SIGKILL each, and reaps it
  BusyLoad(const BusyLoad&) = delete;
  BusyLoad& operator=(const BusyLoad&) = delete;

  const std::vector<pid_t>& pids() const { return pids_; }

 private:
  void stop();
  std::vector<pid_t> pids_;
};

}  // namespace arm::armctl::bench
