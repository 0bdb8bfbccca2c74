// Smoke tests with the real processes over real LCM: garbage at full speed on every channel, and a link that
// loses 10 % of the messages (tests/integration/lossy_lcm_proxy.cpp). The same cases, with counts checked to
// the message, run in-process in tests/nodes.
#include <arm/controller_status_t.hpp>
#include <arm/joint_target_t.hpp>
#include <arm/plant_status_t.hpp>
#include <arm/pose_target_t.hpp>
#include <gtest/gtest.h>
#include <signal.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <map>
#include <regex>
#include <sstream>
#include <thread>

#include "arm_lcm/message_checks.hpp"
#include "arm_loop/clock.hpp"
#include "arm_system.hpp"
#include "hostile_messages.hpp"

namespace arm::test {
namespace {

using namespace std::chrono_literals;

const std::vector<double> kTarget{0.6, 0.9, -0.7};

// Publishes hostile bytes on every channel from a thread of its own, as fast as it can, with its own LCM.
class GarbageFlood {
 public:
  GarbageFlood(const std::string& url, const Channels& channels) : bus_(url), channels_(channels) {
    newest_.seq = -1;  // lcm-gen leaves the fields of a new message uninitialised
    bus_.subscribe(channels.state, [this](const uint8_t* d, size_t n, int64_t) { onState(d, n); });
  }
  ~GarbageFlood() { stop(); }

  void start(std::chrono::milliseconds duration) {
    thread_ = std::thread([this, duration] { run(duration); });
  }
  void stop() {
    if (thread_.joinable()) thread_.join();
  }
  int64_t published() const { return published_; }

 private:
  void onState(const uint8_t* data, size_t size) {
    arm::joint_state_t s;
    // Only the real plant's newest state: never one of our own.
    if (decodeChecked(s, data, size) && !check(s) && s.seq > newest_.seq) newest_ = s;
  }

  void run(std::chrono::milliseconds duration) {
    std::mt19937 rng(20260505);
    const auto fixed = garbageOnEveryChannel(channels_, rng);
    std::vector<Bytes> states;
    Bytes huge(200'000);
    for (auto& b : huge) b = static_cast<uint8_t>(rng());
    const int64_t end = monotonicNs() + std::chrono::nanoseconds(duration).count();
    for (int64_t round = 0; monotonicNs() < end; ++round) {
      bus_.handleReady();
      if (round % 16 == 0 && newest_.seq >= 10) states = garbageStates(newest_, rng);
      for (const auto& [channel, bytes] : fixed) publish(channel, bytes);
      for (const auto& bytes : states) publish(channels_.state, bytes);
      if (round % 50 == 0) {  // a few fragmented messages far beyond any of ours
        publish(channels_.state, huge);
        publish(channels_.command, huge);
      }
    }
  }

  void publish(const std::string& channel, const Bytes& bytes) {
    bus_.publish(channel, bytes.data(), bytes.size());
    ++published_;
  }

  LcmBus bus_;
  Channels channels_;
  arm::joint_state_t newest_;
  std::thread thread_;
  std::atomic<int64_t> published_{0};
};

TEST(FaultInjection, GarbageFloodOnEveryChannelIsCountedAndTheArmStillReachesItsTarget) {
  ArmSystem arm("garbage-flood", 7845);
  arm.startPlant(/*lockstep=*/true);
  arm.startController();
  ASSERT_TRUE(arm.waitFor([&] { return arm.listener().hasStatus() && arm.listener().hasPlantStatus(); }))
      << arm.diagnostics();
  const arm::controller_status_t controller_before = arm.listener().status();
  const arm::plant_status_t plant_before = arm.listener().plantStatus();

  GarbageFlood flood(arm.url(), arm.channels());
  flood.start(3s);
  ASSERT_TRUE(arm.waitFor([&] { return flood.published() > 10'000; })) << "the flood never got going";
  // Sent in the flood (repeated until acknowledged), and the move runs while the flood goes on.
  const int64_t id = arm.sendJointTarget(kTarget);
  const bool moving_in_flood =
      arm.listener().status().target_utime == id && arm.listener().status().trajectory_progress < 1.0;
  flood.stop();
  EXPECT_TRUE(moving_in_flood) << "progress " << arm.listener().status().trajectory_progress;
  ASSERT_TRUE(arm.plant().running()) << arm.diagnostics();
  ASSERT_TRUE(arm.controller().running()) << arm.diagnostics();
  std::printf("garbage flood: %lld messages in 3 s\n", static_cast<long long>(flood.published()));

  ASSERT_TRUE(arm.waitFor([&] { return arm.targetSettled(id); }))
      << "mode " << arm.listener().status().mode << ": " << arm.listener().status().message << ", state_timeouts "
      << arm.listener().status().state_timeouts << "; plant " << arm.listener().plantStatus().command_link << ": "
      << arm.listener().plantStatus().message << ", ticks " << arm.listener().plantStatus().ticks << ", stale "
      << arm.listener().plantStatus().commands_stale << ", conflicts " << arm.listener().plantStatus().command_conflicts
      << "\n" << arm.diagnostics();
  EXPECT_EQ(arm.listener().status().mode, "holding");
  EXPECT_EQ(arm.listener().status().target_utime, id) << "the flood must not replace or drop the target";

  const auto& c = arm.listener().status();
  EXPECT_GT(c.dropped_undecodable, controller_before.dropped_undecodable);
  EXPECT_GT(c.dropped_wrong_size, controller_before.dropped_wrong_size);
  EXPECT_GT(c.dropped_non_finite, controller_before.dropped_non_finite);
  EXPECT_GT(c.dropped_out_of_range, controller_before.dropped_out_of_range);
  EXPECT_GT(c.dropped_not_increasing, controller_before.dropped_not_increasing);
  const auto& p = arm.listener().plantStatus();
  EXPECT_GT(p.dropped_undecodable, plant_before.dropped_undecodable);
  EXPECT_GT(p.dropped_wrong_size, plant_before.dropped_wrong_size);
  EXPECT_GT(p.dropped_non_finite, plant_before.dropped_non_finite);
  EXPECT_GT(p.dropped_out_of_range, plant_before.dropped_out_of_range);
  // None of it looked like a second controller, and the link was never lost.
  EXPECT_EQ(p.command_conflicts, 0) << p.message;
  EXPECT_EQ(p.command_link, "active");
  EXPECT_TRUE(arm.plant().running());
  EXPECT_TRUE(arm.controller().running());
}

// What the proxy printed at exit: forwarded and dropped, by "A->B CHANNEL".
struct ProxyCounts {
  int64_t forwarded = 0;
  int64_t dropped = 0;
  double dropFraction() const {
    return forwarded + dropped > 0 ? static_cast<double>(dropped) / static_cast<double>(forwarded + dropped) : 0.0;
  }
};

std::map<std::string, ProxyCounts> stopProxy(ChildProcess& proxy) {
  proxy.signal(SIGTERM);
  EXPECT_EQ(proxy.wait(10s), 0) << proxy.log();
  std::map<std::string, ProxyCounts> out;
  const std::regex line(R"(lossy_lcm_proxy: (\S+ \S+) forwarded (\d+) dropped (\d+))");
  std::istringstream text(proxy.log());
  for (std::string l; std::getline(text, l);) {
    std::smatch m;
    if (std::regex_search(l, m, line)) out[m[1]] = {std::stoll(m[2]), std::stoll(m[3])};
  }
  return out;
}

// The plant on URL A, the controller (and the test) on URL B, a proxy between them losing 10 %.
std::unique_ptr<ChildProcess> startLossyLink(ArmSystem& arm, int plant_port) {
  const std::string plant_url = privateLcmUrl(plant_port);
  arm.usePlantUrl(plant_url);
  return std::make_unique<ChildProcess>(
      std::vector<std::string>{ARM_LOSSY_PROXY_BIN, "--a", plant_url, "--b", arm.url(), "--drop", "0.1", "--seed", "7"},
      arm.dir() + "/proxy.log");
}

TEST(FaultInjection, TenPercentLossShowsAsSeqGapsInFreeRunningAndTheTargetIsReached) {
  ArmSystem arm("lossy-free-running", 7847);
  auto proxy = startLossyLink(arm, 7848);
  // Real time: a lost state or command is gone for good, a gap in the seq.
  arm.startPlant(/*lockstep=*/false, ArmSystem::patientPeers());
  arm.startController(ArmSystem::patientPeers());
  ASSERT_TRUE(arm.reachedJointTarget(kTarget)) << arm.diagnostics() << "--- proxy ---\n" << proxy->log();
  ASSERT_TRUE(arm.waitFor([&] { return arm.listener().status().states_received > 3000; }));
  const arm::controller_status_t controller = arm.listener().status();
  ASSERT_TRUE(arm.waitFor([&] { return arm.listener().plantStatus().commands_received > 3000; }));
  const arm::plant_status_t plant = arm.listener().plantStatus();
  EXPECT_TRUE(arm.plant().running());
  EXPECT_TRUE(arm.controller().running());
  EXPECT_TRUE(proxy->running());
  const auto counts = stopProxy(*proxy);
  const ProxyCounts states = counts.count("A->B ARM_STATE") ? counts.at("A->B ARM_STATE") : ProxyCounts{};
  const ProxyCounts commands = counts.count("B->A ARM_COMMAND") ? counts.at("B->A ARM_COMMAND") : ProxyCounts{};
  ASSERT_GT(states.dropped, 0) << proxy->log();
  ASSERT_GT(commands.dropped, 0) << proxy->log();
  EXPECT_NEAR(states.dropFraction(), 0.1, 0.03);
  EXPECT_NEAR(commands.dropFraction(), 0.1, 0.03);

  // Each side sees losses as gaps in the seq (the exact counts are checked in-process, tests/nodes: here the
  // machine may add losses of its own).
  EXPECT_GT(controller.states_lost, 0);
  EXPECT_GT(plant.commands_lost, 0);
  // Losses in one session are not a second controller.
  EXPECT_EQ(plant.command_conflicts, 0);
}

}  // namespace
}  // namespace arm::test
