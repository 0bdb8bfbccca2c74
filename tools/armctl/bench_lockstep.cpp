// armctl bench, stage "lockstep": how fast arm-plant --lockstep and arm-controller run through LCM, against the
// floor LCM sets for it: a bare echo and this process exchanging one message each way, back to back, which is
// what a lockstep tick is with nodes that cost nothing.
#include <arm/joint_state_t.hpp>

#include <memory>
#include <stdexcept>
#include <thread>

#include "arm_runtime/arm_listener.hpp"
#include "arm_runtime/channels.hpp"
#include "arm_runtime/clock.hpp"
#include "arm_runtime/lcm_bus.hpp"
#include "arm_runtime/message_checks.hpp"
#include "arm_subprocess/child_process.hpp"
#include "bench_processes.hpp"
#include "bench_stages.hpp"
#include "lcm_echo.hpp"

namespace arm::armctl::bench {
namespace {


// Round trips per second between this process and a bare echo, each sent when the last came back.
double pingPongFloor(const Options& options, const std::string& url, double duration_s, const std::string& log_path) {
  LcmBus bus(url);
  arm::joint_state_t ping{};
  ping.num_joints = kNumJoints;
  ping.position.assign(kNumJoints, 0.1);
  ping.velocity.assign(kNumJoints, 0.2);
  ping.torque.assign(kNumJoints, 0.3);
  arm::joint_state_t pong;
  int64_t answered = -1;
  bus.subscribe(kPongChannel, [&](const uint8_t* data, size_t size, int64_t) {
    if (decodeChecked(pong, data, size)) answered = pong.seq;
  }, LcmBus::Delivery::Each);
  Publisher<arm::joint_state_t> publisher(bus, kPingChannel);
  ChildProcess echo(echoArgs(options, url), log_path);
  // Until the echo answers, slowly; then as fast as the answers come.
  auto exchange = [&](int64_t seq, int timeout_ms) {
    ping.seq = seq;
    publisher.publish(ping);
    const int64_t deadline = monotonicNs() + int64_t{timeout_ms} * 1'000'000;
    while (answered < seq && monotonicNs() < deadline) {
      bus.handleWithin(timeout_ms);
    }
    return answered >= seq;
  };
  int64_t seq = 0;
  const int64_t startup_end = monotonicNs() + kStartupTimeout_ns;
  while (!exchange(seq++, 100)) {
    if (!echo.running() || monotonicNs() > startup_end) throw std::runtime_error("armctl bench: no answer from " + echo.describe());
  }
  const int64_t start = monotonicNs();
  const int64_t end = start + static_cast<int64_t>(duration_s * 1e9);
  int64_t round_trips = 0;
  while (monotonicNs() < end) {
    if (!exchange(seq++, 1000)) continue;  // a lost datagram: the next seq goes out
    ++round_trips;
  }
  return static_cast<double>(round_trips) / (static_cast<double>(monotonicNs() - start) * 1e-9);
}

}  // namespace

StageResult runLockstep(const Options& options, const BenchOptions& bench, const std::string& dir) {
  StageResult r;
  r.name = "lockstep";
  const std::string url = benchUrl(options);
  const SystemConfig config = resolveConfig(options.common);
  const Channels channels = Channels::withPrefix(config.lcm.channel_prefix);
  r.floor_round_trips_per_s = pingPongFloor(options, url, bench.duration_s / 2, dir + "/lockstep-echo.log");

  std::vector<std::string> plant_argv{findBinary("arm-plant", "plant", bench.bin_dir), "--lockstep"};
  std::vector<std::string> controller_argv{findBinary("arm-controller", "controller", bench.bin_dir)};
  for (const std::string& arg : nodeArgs(options, url)) {
    plant_argv.push_back(arg);
    controller_argv.push_back(arg);
  }
  ChildProcess plant(plant_argv, dir + "/lockstep-plant.log");
  ChildProcess controller(controller_argv, dir + "/lockstep-controller.log");
  // The plant's own status says how many ticks it made by when (its utime), so two of them time the run. This
  // process does not listen in between: a third process woken by every message would slow the two it times.
  auto plantStatus = [&](int64_t after_utime) {
    LcmBus bus(url);
    ArmListener listener(bus, channels);
    const int64_t deadline = monotonicNs() + kStartupTimeout_ns;
    while (!(listener.hasPlantStatus() && listener.plantStatus().utime > after_utime && listener.plantStatus().ticks > 0)) {
      if (monotonicNs() > deadline || !plant.running() || !controller.running()) {
        throw std::runtime_error("armctl bench: no lockstep ticks; see " + plant.describe() + " and " + controller.describe());
      }
      listener.spinOnce(20);
    }
    return listener.plantStatus();
  };
  const auto first = plantStatus(0);
  std::this_thread::sleep_for(std::chrono::duration<double>(bench.duration_s / 2));
  const auto last = plantStatus(wallUtime());
  r.ticks_per_s = static_cast<double>(last.ticks - first.ticks) / (static_cast<double>(last.utime - first.utime) * 1e-6);
  controller.stop();
  plant.stop();
  return r;
}

}  // namespace arm::armctl::bench
