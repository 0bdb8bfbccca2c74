// realtime.mode "auto". As root every thread of the running plant and controller has the policy it should: the
// loop (the main thread) and LCM's receive thread SCHED_FIFO at the priority, the log writer and the key watcher
// SCHED_OTHER, each named (read from /proc/PID/task/*/stat). As a user refused real time (RLIMIT_RTPRIO 0, no
// CAP_SYS_NICE: prlimit and setpriv in the child, as realtime_test.cpp does) it logs one warning naming the fix
// and runs on, publishing its status; "on" refused still exits 2.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <string>
#include <vector>

#include "arm_listener/arm_listener.hpp"
#include "arm_loop/clock.hpp"
#include "arm_system.hpp"
#include "file_wait.hpp"
#include "proc_threads.hpp"
#include "arm_subprocess/child_process.hpp"
#include "arm_subprocess/run_command.hpp"
#include "test_directory.hpp"

namespace arm::test {
namespace {

bool mentions(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

size_t occurrences(const std::string& text, const std::string& part) {
  size_t n = 0;
  for (size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
  return n;
}

// The threads of a process by name, each name with the policies and priorities of its threads.
std::multimap<std::string, ThreadPolicy> byName(pid_t pid) {
  std::multimap<std::string, ThreadPolicy> named;
  for (const ThreadPolicy& t : threadPolicies(pid)) named.emplace(t.name, t);
  return named;
}

void expectIntendedPolicies(pid_t pid, const std::string& program, int priority) {
  SCOPED_TRACE(program);
  const auto threads = byName(pid);
  std::string seen;
  for (const auto& [name, t] : threads)
    seen += name + " " + std::to_string(t.policy) + "/" + std::to_string(t.priority) + "; ";
  const std::map<std::string, int> intended = {
      {program, 1}, {"lcm-recv", 1}, {"log-writer", 0}, {"key-watch", 0}};  // 1 SCHED_FIFO, 0 SCHED_OTHER
  for (const auto& [name, policy] : intended) {
    EXPECT_EQ(threads.count(name), 1u) << "one thread named " << name << " in: " << seen;
    for (auto [it, end] = threads.equal_range(name); it != end; ++it) {
      EXPECT_EQ(it->second.policy, policy) << name << " in: " << seen;
      EXPECT_EQ(it->second.priority, policy == 1 ? priority : 0) << name << " in: " << seen;
    }
  }
  for (const auto& [name, t] : threads) {
    EXPECT_EQ(intended.count(name), 1u) << "a thread of no known role: " << name << " in: " << seen;
  }
  const auto loop = std::find_if(threads.begin(), threads.end(), [&](const auto& e) { return e.second.tid == pid; });
  ASSERT_NE(loop, threads.end());
  EXPECT_EQ(loop->first, program) << "the loop is the main thread and keeps the program's name";
}

TEST(RealtimeAuto, EveryThreadOfThePlantAndControllerHasItsIntendedPolicy) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root, so that auto gets real time";
  ArmSystem arm("realtime_auto_threads", 7930);
  const std::string key = arm.dir() + "/arm.key";
  const RunResult keygen =
      runCommand({ARM_ARMCTL_BIN, "keygen", key}, std::chrono::seconds(20), arm.dir() + "/keygen.log");
  ASSERT_EQ(keygen.exit_status, 0) << keygen.output;
  arm.useKey(key);  // the key watcher's thread too
  const std::vector<std::string> auto_mode{"--realtime-mode", "auto", "--rt-priority", "43"};
  std::vector<std::string> plant_args = ArmSystem::patientPeers();
  plant_args.insert(plant_args.end(), auto_mode.begin(), auto_mode.end());
  arm.startPlant(/*lockstep=*/false, plant_args);
  arm.startController(auto_mode);
  ASSERT_TRUE(arm.waitFor([&] { return arm.listener().hasPlantStatus() && arm.listener().hasStatus(); }))
      << arm.diagnostics();
  EXPECT_TRUE(
      waitForLogText(arm.plant(), arm.dir() + "/plant.log", "SCHED_FIFO priority 43, not pinned (realtime.mode auto)"))
      << arm.diagnostics();
  expectIntendedPolicies(arm.plant().pid(), "arm-plant", 43);
  expectIntendedPolicies(arm.controller().pid(), "arm-controller", 43);
}

// The controller as a user without real-time permission, on its own URL.
std::vector<std::string> refusedRealTime(std::vector<std::string> limits, const std::string& caps,
                                         const std::vector<std::string>& args) {
  std::vector<std::string> argv{"/usr/bin/prlimit"};
  argv.insert(argv.end(), limits.begin(), limits.end());
  argv.insert(argv.end(), {"/usr/bin/setpriv", "--inh-caps=" + caps, "--bounding-set=" + caps, "--", ARM_CONTROLLER_BIN,
                           "--lcm-url", privateLcmUrl(7931)});
  argv.insert(argv.end(), args.begin(), args.end());
  return argv;
}

TEST(RealtimeAuto, RefusedItWarnsOnceNamingTheFixAndRunsOn) {
  const std::string dir = testDirectory("realtime_auto_refused");
  LcmBus bus(privateLcmUrl(7931));
  ArmListener listener(bus, Channels::withPrefix(""));
  ChildProcess plant({ARM_PLANT_BIN, "--lcm-url", privateLcmUrl(7931)}, dir + "/plant.log");
  ChildProcess controller(
      refusedRealTime({"--rtprio=0:0", "--memlock=0:0"}, "-sys_nice,-ipc_lock", {"--realtime-mode", "auto"}),
      dir + "/controller.log");
  // It runs on: it answers the plant's states and publishes its status (a bound for a failing test, not a
  // timing assertion).
  auto answering = [&] {
    return listener.hasStatus() && listener.hasPlantStatus() && listener.plantStatus().commands_received > 0;
  };
  const int64_t give_up = monotonicNs() + 60'000'000'000;
  while (!answering() && controller.running() && monotonicNs() < give_up) listener.spinOnce(50);
  ASSERT_TRUE(answering()) << controller.log() << plant.log();
  const std::string log = controller.log();
  EXPECT_EQ(occurrences(log, "real time"), 1u) << "one line about real time: " << log;
  for (const char* part : {"warning", "realtime.mode auto) refused", "SCHED_FIFO at priority 80 refused",
                           "RLIMIT_RTPRIO is 0", "CAP_SYS_NICE missing", "LimitRTPRIO=80", "ulimit -r 80",
                           "cap_sys_nice", "mlockall refused", "LimitMEMLOCK=infinity", "normal scheduling"}) {
    EXPECT_TRUE(mentions(log, part)) << "missing \"" << part << "\" in: " << log;
  }
  EXPECT_EQ(statFields(controller.pid())[41], "0") << "SCHED_OTHER";
  controller.signal(SIGTERM);
  EXPECT_EQ(controller.wait(std::chrono::seconds(10)), 0) << "not 2: auto never stops the process; " << log;
}

TEST(RealtimeAuto, FifoAllowedButMemlockRefusedSaysWhichPartIsMissing) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root, so that SCHED_FIFO is allowed";
  const std::string dir = testDirectory("realtime_auto_partial");
  ChildProcess controller(refusedRealTime({"--memlock=0:0"}, "-ipc_lock", {"--realtime-mode", "auto"}),
                          dir + "/controller.log");
  ASSERT_TRUE(waitForLogText(controller, dir + "/controller.log", "listening on")) << controller.log();
  const std::string log = controller.log();
  EXPECT_EQ(occurrences(log, "real time"), 1u) << log;
  for (const char* part :
       {"warning", "only in part", "mlockall refused", "CAP_IPC_LOCK missing", "running under SCHED_FIFO priority 80",
        "memory NOT locked", "LimitMEMLOCK=infinity", "ulimit -l unlimited"}) {
    EXPECT_TRUE(mentions(log, part)) << "missing \"" << part << "\" in: " << log;
  }
  EXPECT_EQ(statFields(controller.pid())[41], "1") << "SCHED_FIFO";
  controller.signal(SIGTERM);
  EXPECT_EQ(controller.wait(std::chrono::seconds(10)), 0) << log;
}

TEST(RealtimeAuto, OnRefusedStillExitsTwo) {
  const RunResult r = runCommand(refusedRealTime({"--rtprio=0:0"}, "-sys_nice", {"--set", "realtime.mode = 'on'"}),
                                 std::chrono::seconds(20), testDirectory("realtime_on_refused") + "/controller.log");
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_TRUE(mentions(r.output, "SCHED_FIFO at priority 80 refused")) << r.output;
  // --realtime over a unit's --realtime-mode auto: required, whatever came before.
  const RunResult flag =
      runCommand(refusedRealTime({"--rtprio=0:0"}, "-sys_nice", {"--realtime-mode", "auto", "--realtime"}),
                 std::chrono::seconds(20), testDirectory("realtime_on_refused") + "/flag.log");
  EXPECT_EQ(flag.exit_status, 2) << flag.output;
}

}  // namespace
}  // namespace arm::test
