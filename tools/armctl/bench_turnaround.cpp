// armctl bench, stage 2: the controller's turnaround against a bare LCM echo, as a third process sees them.
// The free-running arm-plant publishes ARM_STATE at the loop rate. In turns, arm-controller answers each state
// with an ARM_COMMAND, the bare `armctl lcm-echo` with the same bytes on ARM_BENCH_PONG, and the same echo
// through the nodes' event loop and LcmBus on ARM_BENCH_LOOP_PONG (what the loop costs, without a node's work).
// This process times them from the kernel's receive stamps on its own socket (SO_TIMESTAMP, LCM's recv_utime),
// so its own scheduling stays out of the figures. Turns alternate so that all meet the same moods of a shared
// machine.
#include <arm/joint_command_t.hpp>
#include <arm/joint_state_t.hpp>

#include <array>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "arm_lcm/channels.hpp"
#include "arm_lcm/lcm_bus.hpp"
#include "arm_lcm/message_checks.hpp"
#include "arm_loop/clock.hpp"
#include "arm_loop/latency_histogram.hpp"
#include "arm_subprocess/child_process.hpp"
#include "bench_processes.hpp"
#include "bench_stages.hpp"
#include "lcm_echo.hpp"

namespace arm::armctl::bench {
namespace {

constexpr int kTurns = 2;                      // per responder
constexpr int64_t kSettle_ns = 300'000'000;    // after the first answer, before the figures count

// The receive stamps of recent states by seq, and the turnaround of the first answer to each. Not the plant's
// RoundTripMeter: that one times only answers to the newest state, and an answer that comes after the next
// state (the tail this stage is after) would go untimed.
class TurnaroundMeter {
 public:
  void stateSeen(int64_t seq, int64_t recv_utime) {
    Slot& s = slots_[slotOf(seq)];
    s = {seq, recv_utime, false};
  }
  void answerSeen(int64_t state_seq, int64_t recv_utime) {
    ++answers_;
    Slot& s = slots_[slotOf(state_seq)];
    if (!recording_ || s.seq != state_seq || s.answered) return;
    s.answered = true;
    histogram_.record((recv_utime - s.recv_utime) * 1000);
  }
  void record(bool on) { recording_ = on; }
  int64_t answers() const { return answers_; }
  void report(StageResult& r) const {
    r.round_trip_p50_us = static_cast<double>(histogram_.percentile_ns(0.50)) / 1e3;
    r.round_trip_p99_us = static_cast<double>(histogram_.percentile_ns(0.99)) / 1e3;
    r.round_trip_max_us = static_cast<double>(histogram_.max_ns()) / 1e3;
    r.round_trips = histogram_.count();
  }

 private:
  struct Slot {
    int64_t seq = -1;
    int64_t recv_utime = 0;
    bool answered = false;
  };
  static size_t slotOf(int64_t seq) { return static_cast<size_t>(seq) % kSlots; }
  static constexpr size_t kSlots = 4096;  // four seconds of states at 1 kHz: far more than any answer takes
  std::array<Slot, kSlots> slots_{};
  LatencyHistogram histogram_;
  int64_t answers_ = 0;
  bool recording_ = false;
};

struct Responder {
  std::string name;
  std::vector<std::string> argv;
  TurnaroundMeter meter;
};

class Observer {
 public:
  Observer(const std::string& url, const Channels& channels, Responder& echo, Responder& loop_echo, Responder& controller)
      : bus_(url) {
    bus_.subscribe(channels.state, [&](const uint8_t* data, size_t size, int64_t recv_utime) {
      if (!decodeChecked(state_, data, size) || state_.seq < 0) return;
      for (Responder* r : {&echo, &loop_echo, &controller}) r->meter.stateSeen(state_.seq, recv_utime);
    }, LcmBus::Delivery::Each);
    bus_.subscribe(channels.command, [&](const uint8_t* data, size_t size, int64_t recv_utime) {
      if (decodeChecked(command_, data, size)) controller.meter.answerSeen(command_.state_seq, recv_utime);
    }, LcmBus::Delivery::Each);
    bus_.subscribe(kPongChannel, [&](const uint8_t* data, size_t size, int64_t recv_utime) {
      if (decodeChecked(pong_, data, size)) echo.meter.answerSeen(pong_.seq, recv_utime);
    }, LcmBus::Delivery::Each);
    bus_.subscribe(kLoopPongChannel, [&](const uint8_t* data, size_t size, int64_t recv_utime) {
      if (decodeChecked(pong_, data, size)) loop_echo.meter.answerSeen(pong_.seq, recv_utime);
    }, LcmBus::Delivery::Each);
  }

  // Takes in messages until the monotonic clock reaches `until_ns`, or until `done` says so.
  template <class Done>
  void spinUntil(int64_t until_ns, Done&& done) {
    while (!done()) {
      const int64_t left_ns = until_ns - monotonicNs();
      if (left_ns <= 0) return;
      bus_.handleWithin(static_cast<int>(left_ns / 1'000'000) + 1);
    }
  }
  void spinFor(int64_t duration_ns) {
    spinUntil(monotonicNs() + duration_ns, [] { return false; });
  }
  LcmBus& bus() { return bus_; }

 private:
  LcmBus bus_;
  arm::joint_state_t state_;
  arm::joint_state_t pong_;
  arm::joint_command_t command_;
};

// One turn: starts the responder, waits for its first answer, lets it settle, and records for `record_ns`.
void takeTurn(Observer& observer, Responder& responder, const std::string& log_path, int64_t record_ns,
              const std::function<void()>& on_answering) {
  ChildProcess child(responder.argv, log_path);
  const int64_t answers_before = responder.meter.answers();
  observer.spinUntil(monotonicNs() + kStartupTimeout_ns, [&] { return responder.meter.answers() > answers_before || !child.running(); });
  if (responder.meter.answers() == answers_before) {
    throw std::runtime_error("armctl bench: " + responder.name + " did not answer the plant's states: " + child.describe());
  }
  on_answering();
  observer.spinFor(kSettle_ns);
  responder.meter.record(true);
  observer.spinFor(record_ns);
  responder.meter.record(false);
  if (!child.running()) throw std::runtime_error("armctl bench: " + child.describe() + " ended during the run");
  child.stop();
}

}  // namespace

std::vector<StageResult> runTurnaround(const Options& options, const BenchOptions& bench, const std::string& dir) {
  const std::string url = benchUrl(options);
  const SystemConfig config = resolveConfig(options.common);
  const Channels channels = Channels::withPrefix(config.lcm.channel_prefix);
  std::vector<std::string> plant_argv{findBinary("arm-plant", "plant", bench.bin_dir)};
  const std::vector<std::string> common = nodeArgs(options, url);
  plant_argv.insert(plant_argv.end(), common.begin(), common.end());
  Responder echo{"echo", echoArgs(options, url), {}};  // under real time when the controller is
  echo.argv.insert(echo.argv.end(), {"--listen", channels.state});
  Responder loop_echo{"loop_echo", echo.argv, {}};
  loop_echo.argv.insert(loop_echo.argv.end(), {"--answer", kLoopPongChannel, "--event-loop"});
  Responder controller{"controller", {findBinary("arm-controller", "controller", bench.bin_dir)}, {}};
  controller.argv.insert(controller.argv.end(), common.begin(), common.end());

  auto observer = std::make_unique<Observer>(url, channels, echo, loop_echo, controller);
  ChildProcess plant(plant_argv, dir + "/turnaround-plant.log");
  Publisher<arm::pose_target_t> targets(observer->bus(), channels.pose_target);
  const auto record_ns = static_cast<int64_t>(bench.duration_s * 1e9 / (3 * kTurns));
  for (int turn = 0; turn < kTurns; ++turn) {
    const std::string suffix = "-" + std::to_string(turn + 1) + ".log";
    takeTurn(*observer, echo, dir + "/turnaround-echo" + suffix, record_ns, [] {});
    takeTurn(*observer, loop_echo, dir + "/turnaround-loop-echo" + suffix, record_ns, [] {});
    // The controller turns move the arm, so that its answers cost what a move costs.
    takeTurn(*observer, controller, dir + "/turnaround-controller" + suffix, record_ns,
             [&] { targets.publish(benchTarget(static_cast<size_t>(turn))); });
    if (!plant.running()) throw std::runtime_error("armctl bench: " + plant.describe() + " ended during the run");
  }
  plant.stop();
  std::vector<StageResult> results;
  for (const Responder* r : {&echo, &loop_echo, &controller}) {
    StageResult& result = results.emplace_back();
    result.name = r->name;
    result.turnaround = true;
    r->meter.report(result);
  }
  return results;
}

}  // namespace arm::armctl::bench
