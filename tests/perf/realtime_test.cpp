// --realtime: as root it locks memory and runs the process under SCHED_FIFO at the configured priority (seen in
// /proc), pinned when asked; without the permission it stops with status 2 and names what to raise. The
// failure paths drop the capability in a child (setpriv) and lower the limit (prlimit), as an unprivileged user
// would have them.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <fstream>
#include <string>
#include <vector>

#include "arm_system.hpp"
#include "file_wait.hpp"
#include "proc_threads.hpp"
#include "arm_subprocess/child_process.hpp"
#include "arm_subprocess/run_command.hpp"
#include "test_directory.hpp"

namespace arm::test {
namespace {

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

std::string procStatus(pid_t pid, const std::string& key) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(key + ":", 0) == 0) return line.substr(line.find_first_not_of(" \t", key.size() + 1));
  }
  return "";
}


TEST(Realtime, WithPermissionTheLoopRunsUnderSchedFifoWithLockedMemory) {
  const std::string dir = testDirectory("realtime_ok");
  ChildProcess controller({ARM_CONTROLLER_BIN, "--realtime", "--rt-priority", "42", "--cpu", "0", "--lcm-url",
                           privateLcmUrl(7894)}, dir + "/controller.log");
  ASSERT_TRUE(waitForLogText(controller, dir + "/controller.log", "listening on")) << controller.log();
  EXPECT_TRUE(contains(controller.log(), "real time: memory locked, SCHED_FIFO priority 42, pinned to CPU 0"))
      << controller.log();
  const auto stat = statFields(controller.pid());
  ASSERT_GT(stat.size(), 41u);
  EXPECT_EQ(stat[41], "1") << "policy: 1 is SCHED_FIFO";
  EXPECT_EQ(stat[40], "42") << "rt_priority";
  EXPECT_EQ(procStatus(controller.pid(), "Cpus_allowed_list"), "0");
  EXPECT_NE(procStatus(controller.pid(), "VmLck"), "0 kB") << "mlockall locks the pages";
  controller.signal(SIGTERM);
  EXPECT_EQ(controller.wait(std::chrono::seconds(10)), 0) << controller.log();
}

TEST(Realtime, WithoutItTheDefaultIsNormalScheduling) {
  const std::string dir = testDirectory("realtime_off");
  ChildProcess controller({ARM_CONTROLLER_BIN, "--lcm-url", privateLcmUrl(7894)}, dir + "/controller.log");
  ASSERT_TRUE(waitForLogText(controller, dir + "/controller.log", "listening on")) << controller.log();
  EXPECT_TRUE(contains(controller.log(), "real time: off")) << controller.log();
  EXPECT_EQ(statFields(controller.pid())[41], "0") << "SCHED_OTHER";
}

TEST(Realtime, WithoutCapSysNiceAndRtprioItStopsAndNamesBoth) {
  const RunResult r = runCommand({"/usr/bin/prlimit", "--rtprio=0:0", "/usr/bin/setpriv", "--inh-caps=-sys_nice",
                                  "--bounding-set=-sys_nice", "--", ARM_PLANT_BIN, "--realtime", "--lcm-url",
                                  privateLcmUrl(7894)},
                                 std::chrono::seconds(20), testDirectory("realtime_no_nice") + "/plant.log");
  EXPECT_EQ(r.exit_status, 2) << r.output;
  for (const char* part : {"SCHED_FIFO at priority 80 refused", "CAP_SYS_NICE", "RLIMIT_RTPRIO", "(now 0)",
                           "ulimit -r 80", "rtprio 80", "limits.conf"}) {
    EXPECT_TRUE(contains(r.output, part)) << "missing \"" << part << "\" in: " << r.output;
  }
  EXPECT_FALSE(contains(r.output, "model seed")) << "it must not run on without real time: " << r.output;
}

TEST(Realtime, WithoutMemlockItStopsAndNamesTheLimit) {
  const RunResult r = runCommand({"/usr/bin/prlimit", "--memlock=0:0", "/usr/bin/setpriv", "--inh-caps=-ipc_lock",
                                  "--bounding-set=-ipc_lock", "--", ARM_CONTROLLER_BIN, "--realtime", "--lcm-url",
                                  privateLcmUrl(7894)},
                                 std::chrono::seconds(20), testDirectory("realtime_no_memlock") + "/controller.log");
  EXPECT_EQ(r.exit_status, 2) << r.output;
  for (const char* part : {"mlockall", "CAP_IPC_LOCK", "RLIMIT_MEMLOCK", "ulimit -l"}) {
    EXPECT_TRUE(contains(r.output, part)) << "missing \"" << part << "\" in: " << r.output;
  }
}

TEST(Realtime, BadPriorityOrCpuIsAUsageError) {
  const std::string dir = testDirectory("realtime_usage");
  const RunResult priority = runCommand({ARM_CONTROLLER_BIN, "--realtime", "--rt-priority", "0"},
                                        std::chrono::seconds(20), dir + "/priority.log");
  EXPECT_EQ(priority.exit_status, 2) << priority.output;
  EXPECT_TRUE(contains(priority.output, "--rt-priority")) << priority.output;
  const RunResult config = runCommand({ARM_CONTROLLER_BIN, "--set", "realtime.priority=120"},
                                      std::chrono::seconds(20), dir + "/config.log");
  EXPECT_EQ(config.exit_status, 2) << config.output;
  EXPECT_TRUE(contains(config.output, "'realtime.priority'")) << config.output;
  const RunResult cpu = runCommand({ARM_CONTROLLER_BIN, "--realtime", "--cpu", "1000", "--lcm-url",
                                    privateLcmUrl(7894)}, std::chrono::seconds(20), dir + "/cpu.log");
  EXPECT_EQ(cpu.exit_status, 2) << cpu.output;
  EXPECT_TRUE(contains(cpu.output, "pinning to CPU 1000 failed")) << cpu.output;
}

}  // namespace
}  // namespace arm::test
