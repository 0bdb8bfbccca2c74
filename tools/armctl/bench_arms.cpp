// armctl bench, stage "arms": several arms on one host and one LCM URL, each a free-running arm-plant and an
// arm-controller with its own channel prefix (ARM1_, ARM2_, ...) and its own key, all moved through targets at
// once. Each arm's plant reports its round trip and its late and missed ticks, as in stage "loop".
#include <arm/pose_target_t.hpp>

#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

#include "arm_listener/arm_listener.hpp"
#include "arm_loop/clock.hpp"
#include "arm_signing/message_auth.hpp"
#include "arm_subprocess/child_process.hpp"
#include "bench_processes.hpp"
#include "bench_stages.hpp"

namespace arm::armctl::bench {
namespace {

constexpr int64_t kStatusWait_ns = 3'000'000'000;  // for a status sent after the run
constexpr int64_t kArmsMoveInterval_ns = 3'500'000'000;  // the longest move of benchTarget's takes about 3 s

struct BenchArm {
  std::string name;      // arm1, ...
  SystemConfig config;   // its prefix and key, for this process's own buses
  std::vector<std::unique_ptr<ChildProcess>> children;
};

// A bus that signs and checks as the arm's processes do.
std::unique_ptr<LcmBus> armBus(const std::string& url, const SystemConfig& config) {
  auto bus = std::make_unique<LcmBus>(url);
  authenticateBus(*bus, config);
  return bus;
}

}  // namespace

std::vector<StageResult> runArms(const Options& options, const BenchOptions& bench, const std::string& dir) {
  const std::string url = benchUrl(options);
  const std::vector<std::string> common = nodeArgs(options, url);
  std::vector<BenchArm> arms(static_cast<size_t>(bench.arms));
  for (size_t i = 0; i < arms.size(); ++i) {
    BenchArm& arm = arms[i];
    arm.name = "arm" + std::to_string(i + 1);
    arm.config = resolveConfig(options.common);
    arm.config.lcm.channel_prefix = "ARM" + std::to_string(i + 1) + "_";
    arm.config.security.key_file = dir + "/" + arm.name + ".key";
    writeNewKeyFile(arm.config.security.key_file);
    for (const auto& [binary, folder] : {std::pair{"arm-plant", "plant"}, std::pair{"arm-controller", "controller"}}) {
      std::vector<std::string> argv{findBinary(binary, folder, bench.bin_dir)};
      argv.insert(argv.end(), common.begin(), common.end());
      argv.insert(argv.end(), {"--channel-prefix", arm.config.lcm.channel_prefix, "--set",
                               "security.key_file = '" + arm.config.security.key_file + "'"});
      arm.children.push_back(std::make_unique<ChildProcess>(argv, dir + "/" + arm.name + "-" + folder + ".log"));
    }
  }
  // Running when every controller answers its plant.
  for (BenchArm& arm : arms) {
    auto bus = armBus(url, arm.config);
    ArmListener listener(*bus, Channels::withPrefix(arm.config.lcm.channel_prefix));
    const int64_t deadline = monotonicNs() + kStartupTimeout_ns;
    while (!(listener.hasStatus() && listener.hasPlantStatus() && listener.plantStatus().commands_received > 0)) {
      if (monotonicNs() > deadline) {
        throw std::runtime_error("armctl bench: " + arm.name + " did not start; see " + arm.children[0]->describe() +
                                 " and " + arm.children[1]->describe());
      }
      listener.spinOnce(50);
    }
  }
  // Publish-only buses while the arms run: a listener here would be woken by every arm's every message.
  std::vector<std::unique_ptr<LcmBus>> senders;
  std::vector<std::unique_ptr<Publisher<arm::pose_target_t>>> publishers;
  for (BenchArm& arm : arms) {
    senders.push_back(armBus(url, arm.config));
    publishers.push_back(std::make_unique<Publisher<arm::pose_target_t>>(
        *senders.back(), Channels::withPrefix(arm.config.lcm.channel_prefix).pose_target));
  }
  const int64_t start_utime = wallUtime();
  const int64_t end = monotonicNs() + static_cast<int64_t>(bench.duration_s * 1e9);
  size_t next = 0;
  int64_t last_move = 0;
  while (monotonicNs() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    for (BenchArm& arm : arms) {
      for (auto& c : arm.children) {
        if (!c->running()) throw std::runtime_error("armctl bench: " + c->describe() + " ended during the run");
      }
    }
    if (last_move != 0 && monotonicNs() - last_move < kArmsMoveInterval_ns) continue;
    last_move = monotonicNs();
    for (size_t i = 0; i < arms.size(); ++i) publishers[i]->publish(benchTarget(next + i));  // each its own pose
    ++next;
  }
  std::vector<StageResult> results;
  for (BenchArm& arm : arms) {
    auto bus = armBus(url, arm.config);
    ArmListener listener(*bus, Channels::withPrefix(arm.config.lcm.channel_prefix));
    const int64_t deadline = monotonicNs() + kStatusWait_ns;
    auto fresh = [&] {
      return listener.hasPlantStatus() && listener.plantStatus().utime > start_utime && listener.hasStatus() &&
             listener.status().utime > start_utime;
    };
    while (!fresh() && monotonicNs() < deadline) listener.spinOnce(20);
    if (!fresh()) throw std::runtime_error("armctl bench: no status from " + arm.name + " after the run");
    StageResult r;
    r.name = arm.name;
    copyRoundTrip(r, listener.plantStatus());
    r.overruns = listener.plantStatus().overruns;
    r.targets_accepted = listener.status().targets_accepted;
    r.handler_p50_us = listener.status().handler_latency_p50_us;
    r.handler_p99_us = listener.status().handler_latency_p99_us;
    results.push_back(r);
  }
  for (BenchArm& arm : arms) {
    for (auto& c : arm.children) c->stop();
  }
  return results;
}

}  // namespace arm::armctl::bench
