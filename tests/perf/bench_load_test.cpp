// armctl bench --load N: the busy processes it starts beside the loop run (spinning, named bench-load, at normal
// scheduling even when the bench itself runs real time), and none is left once the load is stopped. Nothing here
// depends on how fast they spin.
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>

#include <cerrno>
#include <fstream>
#include <string>
#include <vector>

#include "bench_load.hpp"

namespace arm::armctl::bench {
namespace {

std::string commOf(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/comm");
  std::string name;
  std::getline(in, name);
  return name;
}

TEST(BenchLoad, StartsItsBusyProcessesAndLeavesNoneBehind) {
  std::vector<pid_t> started;
  {
    const BusyLoad load(3);
    started = load.pids();
    ASSERT_EQ(started.size(), 3u);
    for (const pid_t pid : started) {
      EXPECT_EQ(kill(pid, 0), 0) << pid << " runs";
      // The name is set once the child runs: wait on the condition, not on time.
      while (commOf(pid) != "bench-load" && kill(pid, 0) == 0) sched_yield();
      EXPECT_EQ(commOf(pid), "bench-load");
      EXPECT_EQ(sched_getscheduler(pid), SCHED_OTHER);
    }
  }
  for (const pid_t pid : started) {
    EXPECT_EQ(kill(pid, 0), -1) << pid << " was left behind";
    EXPECT_EQ(errno, ESRCH);
  }
  const BusyLoad none(0);
  EXPECT_TRUE(none.pids().empty());
}

TEST(BenchLoad, ItsProcessesRunAtNormalSchedulingUnderARealTimeBench) {
  sched_param fifo{};
  fifo.sched_priority = 10;
  if (sched_setscheduler(0, SCHED_FIFO, &fifo) != 0) GTEST_SKIP() << "SCHED_FIFO refused here";
  std::vector<pid_t> started;
  {
    const BusyLoad load(1);  // forked under SCHED_FIFO...
    started = load.pids();
    sched_param normal{};
    sched_setscheduler(0, SCHED_OTHER, &normal);  // ...and this test waits at normal scheduling, beside it
    while (commOf(started[0]) != "bench-load" && kill(started[0], 0) == 0) sched_yield();
    EXPECT_EQ(sched_getscheduler(started[0]), SCHED_OTHER);
  }
  EXPECT_EQ(kill(started[0], 0), -1);
}

}  // namespace
}  // namespace arm::armctl::bench
