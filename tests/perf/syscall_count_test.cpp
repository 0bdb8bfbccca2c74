// The controller's system calls per tick, against a bare LCM echo's per message: `strace -c` counts them while
// this test exchanges the same number of messages with each, one at a time as the plant does in lockstep. A
// count is not a timing, so the bound is asserted: no more than the echo's count plus one, the one being the
// poll() of the controller's event loop. Two things beside a tick's own calls are subtracted, and shown: the
// status (sent at 1 Hz here; three calls each: its sendmsg, and its echo by multicast loopback into LCM's
// receive thread, pselect6 and recvmsg), and futex, LCM's two threads meeting on its mutex, which comes and
// goes from run to run in both processes.
// A message the controller takes in late (a period after it came) costs one more call: the loop looks
// for newer ones behind it. So that the other tests running beside this one on a shared machine do not make
// messages late, the echo, the controller, strace (which stops them at every call) and this test's side of the
// exchange run under SCHED_FIFO (the test needs the permission to, as --realtime does).
#include <arm/joint_command_t.hpp>
#include <arm/joint_state_t.hpp>
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>

#include <cctype>
#include <chrono>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "arm_lcm/lcm_bus.hpp"
#include "arm_lcm/message_checks.hpp"
#include "arm_math/types.hpp"
#include "arm_subprocess/run_command.hpp"
#include "arm_system.hpp"
#include "file_wait.hpp"
#include "test_directory.hpp"

namespace arm::test {
namespace {

constexpr int kWarmUp = 200;
constexpr int kCounted = 4000;

struct Count {
  std::map<std::string, int64_t> calls;  // by system call, and "total"
  std::string table;                     // strace's own summary, for the test's output
  int64_t of(const std::string& name) const { return calls.count(name) != 0 ? calls.at(name) : 0; }
};

// A `strace -c` summary's rows: "43.70  0.618619  31  19694  [errors]  pselect6", and the "total" row.
Count readStraceSummary(const std::string& path) {
  std::ifstream in(path);
  std::stringstream all;
  all << in.rdbuf();
  Count c;
  c.table = all.str();
  std::istringstream lines(c.table);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream fields(line);
    std::vector<std::string> f;
    for (std::string w; fields >> w;) f.push_back(w);
    if (f.size() >= 5 && std::isdigit(static_cast<unsigned char>(f[3][0])) != 0) c.calls[f.back()] = std::stoll(f[3]);
  }
  return c;
}

// This test's side of the exchange: it sends request `seq` and takes in messages until the answer to it came.
class Exchanger {
 public:
  using Answered = std::function<int64_t(const uint8_t*, size_t)>;  // the seq a message answers, or -1
  Exchanger(const std::string& url, std::string request_channel, const std::string& answer_channel, Answered answered,
            const std::string& status_channel = "")
      : bus_(url), publisher_(bus_, std::move(request_channel)) {
    bus_.subscribe(answer_channel, [this, answered](const uint8_t* d, size_t n, int64_t) {
      last_answered_ = std::max(last_answered_, answered(d, n));
    }, LcmBus::Delivery::Each);
    if (!status_channel.empty()) {
      bus_.subscribe(status_channel, [this](const uint8_t*, size_t, int64_t) { ++statuses_; }, LcmBus::Delivery::Each);
    }
    request_.num_joints = kNumJoints;
    request_.position.assign(kNumJoints, 0.1);
    request_.velocity.assign(kNumJoints, 0.0);
    request_.torque.assign(kNumJoints, 0.0);
    request_.command_seq = -1;
  }

  // Exchanges `n` messages; false when an answer did not come (the responder is stuck or gone).
  bool exchange(int n) {
    for (int i = 0; i < n; ++i) {
      const int64_t seq = next_seq_++;
      request_.seq = seq;
      request_.utime = 1'000'000 + seq * 1000;  // simulated time, one period per state, as in lockstep
      publisher_.publish(request_);
      auto sent = std::chrono::steady_clock::now();
      const auto deadline = sent + std::chrono::seconds(30);
      while (last_answered_ < seq) {
        const auto now = std::chrono::steady_clock::now();
        if (now > deadline) return false;
        if (now - sent > std::chrono::milliseconds(100)) {
          publisher_.publish(request_);  // the responder was not listening yet: the same request again
          sent = now;
        }
        bus_.handleWithin(100);
      }
    }
    return true;
  }

  // Takes in what came meanwhile (the statuses of a responder that is not being asked anything).
  void drain(std::chrono::milliseconds for_how_long) {
    const auto end = std::chrono::steady_clock::now() + for_how_long;
    while (std::chrono::steady_clock::now() < end) bus_.handleWithin(10);
  }
  int64_t statuses() const { return statuses_; }

 private:
  LcmBus bus_;
  Publisher<arm::joint_state_t> publisher_;
  arm::joint_state_t request_;
  int64_t next_seq_ = 0;
  int64_t last_answered_ = -1;
  int64_t statuses_ = 0;
};

struct PerMessage {
  double total = 0;     // every call
  double tick_path = 0; // without the statuses' calls and futex
};

// strace -c over exactly kCounted exchanges with the responder, after a warm-up; system calls per exchange.
PerMessage syscallsPerExchange(ChildProcess& responder, Exchanger& exchanger, const std::string& dir, const std::string& name) {
  EXPECT_TRUE(exchanger.exchange(kWarmUp)) << responder.describe();
  const std::string summary = dir + "/" + name + ".strace";
  const std::string log = dir + "/" + name + "-strace.log";
  // -f with -p attaches every thread the process has: LCM's receive thread does half the work.
  ChildProcess strace({"chrt", "--fifo", "70", "strace", "-f", "-c", "-o", summary, "-p", std::to_string(responder.pid())},
                      log);
  EXPECT_TRUE(waitForLogText(strace, log, "attached")) << strace.describe();
  const int64_t statuses_before = exchanger.statuses();
  EXPECT_TRUE(exchanger.exchange(kCounted)) << responder.describe();
  strace.signal(SIGINT);
  EXPECT_TRUE(strace.wait(std::chrono::seconds(30)).has_value()) << strace.describe();
  exchanger.drain(std::chrono::milliseconds(20));
  const int64_t statuses = exchanger.statuses() - statuses_before;
  const Count count = readStraceSummary(summary);
  // strace's attaching interrupts the wait it finds the process in: the kernel restarts it once.
  const int64_t beside = 3 * statuses + count.of("futex") + count.of("restart_syscall");
  std::cout << name << ": " << count.of("total") << " system calls over " << kCounted << " exchanges, " << statuses
            << " statuses, " << count.of("futex") << " futex\n" << count.table;
  return {static_cast<double>(count.of("total")) / kCounted, static_cast<double>(count.of("total") - beside) / kCounted};
}

// SCHED_FIFO for this thread, and the LCM threads it starts from now on, until the scope ends.
class FifoScope {
 public:
  FifoScope() {
    sched_param p{};
    p.sched_priority = 60;
    ok_ = sched_getparam(0, &old_param_) == 0 && (old_policy_ = sched_getscheduler(0)) >= 0 &&
          sched_setscheduler(0, SCHED_FIFO, &p) == 0;
  }
  ~FifoScope() {
    if (ok_) sched_setscheduler(0, old_policy_, &old_param_);
  }
  bool ok() const { return ok_; }

 private:
  sched_param old_param_{};
  int old_policy_ = SCHED_OTHER;
  bool ok_ = false;
};

TEST(SyscallCount, TheControllerMakesAtMostOneCallPerTickMoreThanABareLcmEcho) {
  const FifoScope fifo;
  ASSERT_TRUE(fifo.ok()) << "SCHED_FIFO refused: the count runs with real-time permission, as --realtime needs";
  const std::string dir = testDirectory("syscall_count");
  const std::string echo_url = privateLcmUrl(7896);
  ChildProcess echo({ARM_ARMCTL_BIN, "lcm-echo", "--lcm-url", echo_url, "--realtime"}, dir + "/echo.log");
  Exchanger to_echo(echo_url, "ARM_BENCH_PING", "ARM_BENCH_PONG", [](const uint8_t* d, size_t n) -> int64_t {
    arm::joint_state_t pong;
    return decodeChecked(pong, d, n) ? pong.seq : -1;
  });
  const PerMessage echo_calls = syscallsPerExchange(echo, to_echo, dir, "echo");

  ArmSystem arm("syscall_count", 7897);
  // The status is a per-second cost, not a tick's: at 1 Hz it stays out of the count (and is subtracted).
  arm.startController({"--realtime", "--set", "controller.status_rate_hz = 1"});
  Exchanger to_controller(privateLcmUrl(7897), arm.channels().state, arm.channels().command,
                          [](const uint8_t* d, size_t n) -> int64_t {
                            arm::joint_command_t command;
                            return decodeChecked(command, d, n) ? command.state_seq : -1;
                          }, arm.channels().controller_status);
  const PerMessage controller_calls = syscallsPerExchange(arm.controller(), to_controller, dir, "controller");

  std::cout << "system calls per message, all / a tick's own: bare LCM echo " << echo_calls.total << " / "
            << echo_calls.tick_path << ", arm-controller " << controller_calls.total << " / " << controller_calls.tick_path
            << "\n";
  EXPECT_GE(echo_calls.tick_path, 5.0) << "strace counted too little: was every thread attached?";
  // A few calls at the window's edges (a status in flight as strace detaches): 1 % of a call per tick.
  EXPECT_LE(controller_calls.tick_path, echo_calls.tick_path + 1.0 + 0.01);
}

struct SimCount {
  Count count;
  int64_t ticks = 0;
};

// arm-sim on `scenario` under `strace -f -c`, without a log (whose file writes are not the loop's), its status at
// 20 Hz, and nothing but its JSON report on the output.
SimCount straceArmSim(const std::string& scenario, const std::string& dir, const std::string& name) {
  const std::string summary = dir + "/" + name + ".strace";
  const RunResult r = runCommand({"strace", "-f", "-c", "-o", summary, ARM_SIM_BIN, scenario, "--log", "", "--json",
                                  "--log-level", "off", "--set", "controller.status_rate_hz = 20"},
                                 std::chrono::seconds(120), dir + "/" + name + ".log");
  EXPECT_EQ(r.exit_status, 0) << r.output;
  SimCount c{readStraceSummary(summary)};
  const auto report = nlohmann::json::parse(r.output, nullptr, false);
  EXPECT_TRUE(report.is_object() && report.contains("ticks")) << r.output;
  if (report.is_object() && report.contains("ticks")) c.ticks = report["ticks"].get<int64_t>();
  std::cout << name << ": " << c.count.of("total") << " system calls over " << c.ticks << " ticks\n" << c.count.table;
  return c;
}

// memq:// writes its notify pipe once for every message and reads it back once, so a tick of a state and a
// command costs four calls; the controller's status (20 Hz) adds two each. What a tick costs beyond the start,
// the difference of a long scenario and a short one, must be that and no more: no poll() before each message.
TEST(SyscallCount, ArmSimMakesOnlyMemqsOwnCallsATick) {
  const std::string dir = testDirectory("syscall_count_sim");
  std::ofstream(dir + "/short.toml") << "[[move]]\npose = [0.30, 0.10, 30.0]\n";
  const SimCount short_run = straceArmSim(dir + "/short.toml", dir, "short");
  const SimCount long_run = straceArmSim(ARM_DEMO_SCENARIO, dir, "demo");
  ASSERT_GT(long_run.ticks - short_run.ticks, 10'000);
  const auto perTick = [&](const std::string& call) {
    return static_cast<double>(long_run.count.of(call) - short_run.count.of(call)) /
           static_cast<double>(long_run.ticks - short_run.ticks);
  };
  // futex is spdlog's logging thread; the clocks are system calls only on a machine whose clock has no vDSO.
  const double per_tick =
      perTick("total") - perTick("futex") - perTick("clock_gettime") - perTick("gettimeofday");
  std::cout << "arm-sim, system calls per tick: " << per_tick << " (write " << perTick("write") << ", read "
            << perTick("read") << ", poll " << perTick("poll") << ")\n";
  EXPECT_GE(perTick("write"), 2.0) << "strace counted too little";
  EXPECT_GE(perTick("read"), 2.0) << "strace counted too little";
  EXPECT_EQ(long_run.count.of("poll"), short_run.count.of("poll"));
  EXPECT_LE(per_tick, 4.0 + 2 * 20.0 / 1000.0 + 0.01);
}

}  // namespace
}  // namespace arm::test
