// armctl bench, stage 1: raw LCM ping-pong against `armctl lcm-echo`.
#include <arm/joint_state_t.hpp>
#include <poll.h>

#include <cerrno>
#include <cmath>
#include <stdexcept>

#include "arm_lcm/lcm_bus.hpp"
#include "arm_lcm/message_checks.hpp"
#include "arm_loop/clock.hpp"
#include "arm_loop/latency_report.hpp"
#include "arm_loop/periodic_timer.hpp"
#include "arm_loop/round_trip_meter.hpp"
#include "arm_subprocess/child_process.hpp"
#include "bench_processes.hpp"
#include "bench_stages.hpp"
#include "lcm_echo.hpp"

namespace arm::armctl::bench {

arm::joint_state_t benchState() {
  arm::joint_state_t state{};
  state.num_joints = kNumJoints;
  state.position.assign(kNumJoints, 0.1);
  state.velocity.assign(kNumJoints, 0.2);
  state.torque.assign(kNumJoints, 0.3);
  state.command_seq = -1;
  return state;
}

StageResult runBaseline(const Options& options, const BenchOptions& bench, const SystemConfig& config,
                        const std::string& dir) {
  StageResult r;
  r.name = "baseline";
  const std::string url = benchUrl(options);
  LcmBus bus(url);
  const auto period_ns = static_cast<int64_t>(std::llround(config.loop.period_s() * 1e9));
  RoundTripMeter meter(period_ns);
  arm::joint_state_t pong;
  bool got_pong = false;
  bus.subscribe(kPongChannel, [&](const uint8_t* data, size_t size, int64_t) {
    if (!decodeChecked(pong, data, size)) return;
    got_pong = true;
    meter.commandArrived(pong.seq, monotonicNs());
  });
  ChildProcess echo(echoArgs(options, url), dir + "/lcm-echo.log");  // as the loop runs
  arm::joint_state_t ping = benchState();
  Publisher<arm::joint_state_t> publisher(bus, kPingChannel);
  // Until the echo answers (it takes a moment to start), slowly.
  for (int i = 0; i < 100 && !got_pong; ++i) {
    ping.seq = -2 - i;
    publisher.publish(ping);
    bus.handleWithin(100);
    if (!echo.running()) throw std::runtime_error("armctl bench: the echo process ended: " + echo.describe());
  }
  if (!got_pong) throw std::runtime_error("armctl bench: no answer from " + echo.describe());
  meter = RoundTripMeter(period_ns);
  LatencyHistogram jitter;
  PeriodicTimer timer(period_ns, &jitter);
  const int64_t end = monotonicNs() + static_cast<int64_t>(bench.duration_s * 1e9);
  pollfd fds[2] = {{bus.fileno(), POLLIN, 0}, {timer.fd(), POLLIN, 0}};
  int64_t seq = 0;
  while (monotonicNs() < end) {
    if (poll(fds, 2, 100) < 0 && errno != EINTR) throw std::runtime_error("poll failed");
    if (fds[0].revents != 0) bus.handleReady();
    if (fds[1].revents != 0 && timer.consumeExpirations() > 0) {
      ping.seq = seq;
      ping.utime = wallUtime();
      meter.statePublished(seq++, monotonicNs());
      publisher.publish(ping);
    }
  }
  reportRoundTrip(r, meter);
  reportWakeupJitter(r, jitter);
  r.overruns = timer.overruns();
  return r;
}

}  // namespace arm::armctl::bench
