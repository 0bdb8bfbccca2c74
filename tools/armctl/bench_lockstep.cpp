// armctl bench, stage "lockstep": how fast arm-plant --lockstep and arm-controller run through LCM, against the
// floor LCM sets for it: the bare echo and this process, both on LCM's C API alone, exchanging one message each
// way back to back, which is what a lockstep tick is with nodes that cost nothing.
#include <arm/joint_state_t.hpp>
#include <lcm/lcm.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "arm_listener/arm_listener.hpp"
#include "arm_lcm/channels.hpp"
#include "arm_lcm/lcm_bus.hpp"
#include "arm_loop/clock.hpp"
#include "arm_subprocess/child_process.hpp"
#include "bench_processes.hpp"
#include "bench_stages.hpp"
#include "lcm_echo.hpp"

namespace arm::armctl::bench {
namespace {

struct PingPong {
  lcm_t* lcm;
  std::vector<uint8_t> ping;
  int64_t answers = 0;
};

// Each answer sends the next ping from inside LCM's handler, as the echo answers from inside its own.
void answered(const lcm_recv_buf_t* /*rbuf*/, const char* /*channel*/, void* user) {
  auto* p = static_cast<PingPong*>(user);
  ++p->answers;
  lcm_publish(p->lcm, kPingChannel, p->ping.data(), static_cast<unsigned int>(p->ping.size()));
}

// Round trips per second between this process and the bare echo, both on LCM's C API alone, a message the size
// of ARM_STATE each way, each sent when the last came back.
double pingPongFloor(const Options& options, const std::string& url, double duration_s, const std::string& log_path) {
  std::unique_ptr<lcm_t, void (*)(lcm_t*)> lcm(lcm_create(url.c_str()), lcm_destroy);
  if (!lcm) throw std::runtime_error("armctl bench: LCM could not start on " + url);
  const arm::joint_state_t state = benchState();
  PingPong p{lcm.get(), std::vector<uint8_t>(static_cast<size_t>(state.getEncodedSize()))};
  state.encode(p.ping.data(), 0, static_cast<int>(p.ping.size()));
  lcm_subscribe(lcm.get(), kPongChannel, &answered, &p);
  auto send = [&] { lcm_publish(lcm.get(), kPingChannel, p.ping.data(), static_cast<unsigned int>(p.ping.size())); };
  ChildProcess echo(echoArgs(options, url), log_path);
  // Until the echo answers (it takes a moment to start), a ping every 100 ms.
  const int64_t startup_end = monotonicNs() + kStartupTimeout_ns;
  while (p.answers == 0) {
    if (!echo.running() || monotonicNs() > startup_end) throw std::runtime_error("armctl bench: no answer from " + echo.describe());
    send();
    lcm_handle_timeout(lcm.get(), 100);
  }
  const int64_t start = monotonicNs();
  const int64_t end = start + static_cast<int64_t>(duration_s * 1e9);
  const int64_t before = p.answers;
  while (monotonicNs() < end) {
    if (lcm_handle_timeout(lcm.get(), 100) == 0) send();  // a lost datagram stopped the exchange: start it again
  }
  return static_cast<double>(p.answers - before) / (static_cast<double>(monotonicNs() - start) * 1e-9);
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
