// armctl doctor's real-time readings in force: a thread's policy and priority parsed from /proc's stat line (a
// comm with spaces and parentheses too), the kernel's real-time throttle judged, each arm process's threads
// listed by name with a warning when its loop is not SCHED_FIFO (naming the refusal when its config asks for real
// time), when LCM's thread is not real time beside a real-time loop and when a helper thread is; what a process
// asked for, read back from its command line and config; and the reading of a live process: this test's own.
#include <gtest/gtest.h>
#include <sched.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <thread>

#include "doctor_process_config.hpp"
#include "doctor_threads.hpp"

namespace arm::doctor {
namespace {

// A real stat line of a SCHED_FIFO 80 thread (fields 40 and 41 are 80 and 1), its comm holding ") (".
const char* kFifoStat =
    "4242 (arm (x) plant) S 1 4242 4242 0 -1 4194560 1032 0 0 0 12 7 0 0 -81 0 3 0 123456 31457280 2048 "
    "18446744073709551615 1 1 0 0 0 0 0 4096 0 0 0 0 17 1 80 1 0 0 0 0 0 0 0 0 0 0 0\n";

TEST(DoctorThreads, ParsesPolicyAndPriorityPastACommWithParentheses) {
  const auto t = parseThreadStat(kFifoStat);
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->tid, 4242);
  EXPECT_EQ(t->name, "arm (x) plant");
  EXPECT_EQ(t->policy, SCHED_FIFO);
  EXPECT_EQ(t->priority, 80);
  EXPECT_FALSE(parseThreadStat("4242 (cut) S 1 2 3").has_value());
  EXPECT_FALSE(parseThreadStat("no parentheses at all").has_value());
}

TEST(DoctorThreads, TheThrottleWarnsWhenOffOrZeroAndSaysTheShareOtherwise) {
  EXPECT_EQ(checkRtThrottle({950000, 1000000}).level, Level::Ok);
  EXPECT_NE(checkRtThrottle({950000, 1000000}).detail.find("95 %"), std::string::npos);
  const Check off = checkRtThrottle({-1, 1000000});
  EXPECT_EQ(off.level, Level::Warn);
  ASSERT_FALSE(off.fix.empty());
  EXPECT_NE(off.fix[0].find("kernel.sched_rt_runtime_us=950000"), std::string::npos);
  EXPECT_EQ(checkRtThrottle({0, 1000000}).level, Level::Warn);
  EXPECT_EQ(checkRtThrottle({std::nullopt, std::nullopt}).level, Level::Skip);
}

TEST(DoctorThreads, AProcessWhoseLoopIsNotRealTimeWarnsWithTheFlag) {
  const ProcessThreads fifo{10, "arm-plant", {{10, "arm-plant", SCHED_FIFO, 80}, {11, "arm-plant", SCHED_OTHER, 0}}};
  const ProcessThreads normal{20, "arm-controller", {{20, "arm-controller", SCHED_OTHER, 0}}};
  const std::vector<Check> checks = checkArmThreads({fifo, normal});
  ASSERT_EQ(checks.size(), 2u);
  EXPECT_EQ(checks[0].name, "arm-plant threads");
  EXPECT_EQ(checks[0].level, Level::Ok);
  EXPECT_NE(checks[0].detail.find("10 arm-plant SCHED_FIFO 80, 11 arm-plant SCHED_OTHER"), std::string::npos)
      << checks[0].detail;
  EXPECT_EQ(checks[1].level, Level::Warn);
  ASSERT_FALSE(checks[1].fix.empty());
  EXPECT_NE(checks[1].fix[0].find("arm-controller --realtime"), std::string::npos);
  EXPECT_EQ(checkArmThreads({}).front().level, Level::Skip);
}

TEST(DoctorThreads, ReadsEveryThreadOfALiveProcessMainThreadFirst) {
  std::promise<void> read;
  std::thread worker([done = read.get_future()]() mutable { done.wait(); });  // alive while the process is read
  const ProcessThreads self = readProcessThreads(static_cast<int>(::getpid()), "this test");
  read.set_value();
  worker.join();
  ASSERT_GE(self.threads.size(), 2u);
  EXPECT_EQ(self.threads.front().tid, ::getpid());
  EXPECT_EQ(self.threads.front().policy, ::sched_getscheduler(0));
}

TEST(DoctorThreads, EveryThreadAsIntendedIsOkAndListedByName) {
  const ProcessThreads p{10, "arm-plant",
                         {{10, "arm-plant", SCHED_FIFO, 80}, {11, "log-writer", SCHED_OTHER, 0},
                          {12, "lcm-recv", SCHED_FIFO, 80}, {13, "key-watch", SCHED_OTHER, 0}},
                         RealtimeMode::Auto};
  const Check c = checkArmThreads({p}).front();
  EXPECT_EQ(c.level, Level::Ok) << c.detail;
  EXPECT_NE(c.detail.find("(realtime.mode auto): 10 arm-plant SCHED_FIFO 80, 11 log-writer SCHED_OTHER, "
                          "12 lcm-recv SCHED_FIFO 80, 13 key-watch SCHED_OTHER"),
            std::string::npos)
      << c.detail;
}

TEST(DoctorThreads, ALoopNotRealTimeThoughItsConfigAsksForItNamesTheRefusalAndTheLimits) {
  for (const RealtimeMode asked : {RealtimeMode::Auto, RealtimeMode::On}) {
    const ProcessThreads p{20, "arm-controller", {{20, "arm-controller", SCHED_OTHER, 0}}, asked};
    const Check c = checkArmThreads({p}).front();
    EXPECT_EQ(c.level, Level::Warn);
    EXPECT_NE(c.detail.find(std::string("asks for real time (realtime.mode ") + toString(asked) + ")"),
              std::string::npos) << c.detail;
    ASSERT_FALSE(c.fix.empty());
    EXPECT_NE(c.fix[0].find("LimitRTPRIO="), std::string::npos) << c.fix[0];
    EXPECT_NE(c.fix[0].find("ulimit -r"), std::string::npos) << c.fix[0];
  }
  // Off, it asked for none: the fix says how to ask.
  const ProcessThreads asked_none{20, "arm-controller", {{20, "arm-controller", SCHED_OTHER, 0}}, RealtimeMode::Off};
  const Check off = checkArmThreads({asked_none}).front();
  EXPECT_EQ(off.level, Level::Warn);
  ASSERT_EQ(off.fix.size(), 2u);
  EXPECT_NE(off.fix[1].find("realtime.mode = \"auto\""), std::string::npos) << off.fix[1];
}

TEST(DoctorThreads, LcmsThreadNotRealTimeBesideARealTimeLoopWarns) {
  const ProcessThreads p{10, "arm-plant", {{10, "arm-plant", SCHED_FIFO, 80}, {12, "lcm-recv", SCHED_OTHER, 0}},
                         RealtimeMode::Auto};
  const Check c = checkArmThreads({p}).front();
  EXPECT_EQ(c.level, Level::Warn);
  EXPECT_NE(c.detail.find("LCM's receive thread 12 runs at normal scheduling"), std::string::npos) << c.detail;
}

TEST(DoctorThreads, AHelperThreadUnderRealTimeWarns) {
  for (const char* helper : {"log-writer", "can-log", "key-watch"}) {
    const ProcessThreads p{30, "arm-bridge", {{30, "arm-bridge", SCHED_FIFO, 80}, {31, helper, SCHED_FIFO, 80}},
                           RealtimeMode::Auto};
    const Check c = checkArmThreads({p}).front();
    EXPECT_EQ(c.level, Level::Warn) << helper;
    EXPECT_NE(c.detail.find(std::string(helper) + " (31) runs real time"), std::string::npos) << c.detail;
  }
}

TEST(DoctorProcessConfig, ReadsTheModeFromTheCommandLineAndTheConfigItNames) {
  char pattern[] = "/tmp/doctor-config-XXXXXX";
  ASSERT_NE(mkdtemp(pattern), nullptr);
  const std::string dir = pattern;
  std::ofstream(dir + "/auto.toml") << "[realtime]\nmode = \"auto\"\n";
  EXPECT_EQ(askedRealtime({"arm-plant"}, dir), RealtimeMode::Off);  // the built-in default
  EXPECT_EQ(askedRealtime({"arm-plant", "--config", "auto.toml"}, dir), RealtimeMode::Auto);  // relative to its cwd
  EXPECT_EQ(askedRealtime({"arm-plant", "--config=" + dir + "/auto.toml"}, "/"), RealtimeMode::Auto);
  EXPECT_EQ(
      askedRealtime({"arm-plant", "--config", "auto.toml", "--set", "realtime.mode = 'off'", "--lcm-url", "x"}, dir),
      RealtimeMode::Off);
  EXPECT_EQ(askedRealtime({"arm-plant", "--realtime-mode", "auto", "--realtime-mode", "on"}, dir), RealtimeMode::On);
  EXPECT_EQ(askedRealtime({"arm-plant", "--config", "auto.toml", "--realtime"}, dir), RealtimeMode::On);
  EXPECT_EQ(askedRealtime({"arm-plant", "--config", "gone.toml"}, dir), std::nullopt);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace arm::doctor
