// armctl bench, stages 2 and 3 on this machine: the real processes moving through targets, with the figures
// the plant (stage 2) or the bridge (stage 3) reports in its status.
#include <arm/pose_target_t.hpp>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

#include "arm_listener/arm_listener.hpp"
#include "arm_loop/clock.hpp"
#include "arm_subprocess/child_process.hpp"
#include "bench_processes.hpp"
#include "bench_stages.hpp"

namespace arm::armctl::bench {
namespace {

constexpr int64_t kSecond_ns = 1'000'000'000;

// Moves the arm from target to target for the duration, sending a new pose every few seconds. The bench does
// not listen meanwhile: on a 2-core machine a third process woken by every ARM_STATE and ARM_COMMAND (LCM's
// multicast reaches every socket on the port) would slow the very loop it measures. A publish-only LCM
// instance opens no receive socket.
void moveThroughTargets(const std::string& url, const Channels& channels, double duration_s,
                        const std::vector<ChildProcess*>& children) {
  constexpr int64_t kMoveInterval_ns = 3'500'000'000;  // the longest move of kTargets takes about 3 s
  LcmBus bus(url);
  Publisher<arm::pose_target_t> publisher(bus, channels.pose_target);
  arm::pose_target_t target{};
  size_t next = 0;
  int64_t last_move = 0;
  int64_t last_send = 0;
  int sends = 0;
  const int64_t end = monotonicNs() + static_cast<int64_t>(duration_s * 1e9);
  while (monotonicNs() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    for (ChildProcess* c : children) {
      if (!c->running()) throw std::runtime_error("armctl bench: " + c->describe() + " ended during the run");
    }
    const int64_t now = monotonicNs();
    if (last_move == 0 || now - last_move > kMoveInterval_ns) {
      target = benchTarget(next++);
      last_move = now;
      sends = 0;
    }
    if (sends < 3 && now - last_send > 100'000'000) {  // a repeat (same utime) is not a new move: UDP may drop one
      publisher.publish(target);
      last_send = now;
      ++sends;
    }
  }
}

// Waits for statuses sent after `since_utime`, so the figures cover the whole run.
void waitForFreshStatus(ArmListener& listener, int64_t since_utime, bool bridge) {
  const int64_t deadline = monotonicNs() + 3 * kSecond_ns;
  auto fresh = [&] {
    const bool source = bridge ? listener.hasBridgeStatus() && listener.bridgeStatus().utime > since_utime
                               : listener.hasPlantStatus() && listener.plantStatus().utime > since_utime;
    return source && listener.hasStatus() && listener.status().utime > since_utime;
  };
  while (!fresh() && monotonicNs() < deadline) listener.spinOnce(20);
  if (!fresh()) throw std::runtime_error("armctl bench: no status after the run");
}

}  // namespace

arm::pose_target_t benchTarget(size_t index) {
  struct Pose {
    double x, y, alpha_deg;
  };
  constexpr Pose kPoses[] = {{0.3, 0.1, 30}, {0.15, 0.25, 90}, {0.32, -0.12, -20}, {0.25, 0.05, 10}};
  const Pose& p = kPoses[index % std::size(kPoses)];
  arm::pose_target_t target{};
  target.utime = wallUtime();
  target.x = p.x;
  target.y = p.y;
  target.alpha = p.alpha_deg * M_PI / 180.0;
  target.elbow = arm::pose_target_t::ELBOW_DEFAULT;
  return target;
}

StageResult runLoop(const Options& options, const BenchOptions& bench, const std::string& dir, bool with_bridge) {
  StageResult r;
  r.name = with_bridge ? "bridge" : "loop";
  const std::string url = benchUrl(options);
  const std::vector<std::string> common = nodeArgs(options, url);
  auto args = [&](const std::string& bin, std::vector<std::string> extra) {
    std::vector<std::string> a{bin};
    a.insert(a.end(), common.begin(), common.end());
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  const SystemConfig config = resolveConfig(options.common);
  const Channels channels = Channels::withPrefix(config.lcm.channel_prefix);
  auto bus = std::make_unique<LcmBus>(url);
  auto listener = std::make_unique<ArmListener>(*bus, channels);
  std::vector<std::unique_ptr<ChildProcess>> children;
  if (with_bridge) {
    children.push_back(std::make_unique<ChildProcess>(
        args(findBinary("arm-plant", "plant", bench.bin_dir), {"--can", bench.can}), dir + "/plant-can.log"));
    // --arm: the bridge starts disarmed otherwise, and the stage waits for it to be armed.
    children.push_back(std::make_unique<ChildProcess>(
        args(findBinary("arm-bridge", "bridge", bench.bin_dir), {"--can", bench.can, "--arm"}), dir + "/bridge.log"));
  } else {
    children.push_back(std::make_unique<ChildProcess>(args(findBinary("arm-plant", "plant", bench.bin_dir), {}),
                                                      dir + "/plant.log"));
  }
  children.push_back(std::make_unique<ChildProcess>(
      args(findBinary("arm-controller", "controller", bench.bin_dir), {}), dir + "/controller.log"));
  std::vector<ChildProcess*> watched;
  for (auto& c : children) watched.push_back(c.get());
  // Running when the controller answers: the source's status shows commands.
  const int64_t deadline = monotonicNs() + 30 * kSecond_ns;
  auto running = [&] {
    if (!listener->hasStatus()) return false;
    if (with_bridge) return listener->hasBridgeStatus() && listener->bridgeStatus().state == "armed" &&
                            listener->bridgeStatus().commands_received > 0;
    return listener->hasPlantStatus() && listener->plantStatus().commands_received > 0;
  };
  while (!running()) {
    if (monotonicNs() > deadline) {
      std::string logs;
      for (ChildProcess* c : watched) logs += " " + c->describe();
      throw std::runtime_error("armctl bench: the " + r.name + " did not start within 30 s; see" + logs);
    }
    listener->spinOnce(50);
  }
  listener.reset();
  bus.reset();
  moveThroughTargets(url, channels, bench.duration_s, watched);
  bus = std::make_unique<LcmBus>(url);
  listener = std::make_unique<ArmListener>(*bus, channels);
  waitForFreshStatus(*listener, wallUtime(), with_bridge);
  if (with_bridge) {
    copyRoundTrip(r, listener->bridgeStatus());
  } else {
    copyRoundTrip(r, listener->plantStatus());
    r.overruns = listener->plantStatus().overruns;
  }
  r.targets_accepted = listener->status().targets_accepted;
  r.handler_p50_us = listener->status().handler_latency_p50_us;
  r.handler_p99_us = listener->status().handler_latency_p99_us;
  for (auto& c : children) c->stop();
  return r;
}

}  // namespace arm::armctl::bench
