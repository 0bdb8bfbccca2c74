// arm-plant --can in-process: CanPlantNode (the simulated arm behind emulated ODrive axes) and a real
// BridgeNode on a fake CAN bus (bridge_chain.hpp), each with its own in-memory LCM, on a test clock advanced 1 ms
// a tick.
#include "can_plant_node.hpp"

#include <gtest/gtest.h>

#include "bridge_chain.hpp"

namespace arm::test {
namespace {

constexpr int64_t kMs = 1'000'000;

class CanPlantNodeTest : public ::testing::Test {
 protected:
  explicit CanPlantNodeTest(const CanPlantOptions& options = {})
      : chain_(parseConfig("", "can_plant_node_test.toml")),
        plant_lcm_("memq://"),
        plant_(config_, options, plant_lcm_, plant_can_, clock_) {
    plant_.start(clock_.monotonicNs());
  }

  // One tick of both loops: the drives hear the bus, the arm steps and they report; then the bridge.
  void tick() {
    clock_.advance(kMs);
    const int64_t now = clock_.monotonicNs();
    plant_.receiveFrames(now);
    plant_.onTick(1, now);
    chain_.bridgeStep(now);
  }
  bool tickUntil(const std::function<bool()>& done, int max_ticks) {
    for (int i = 0; i < max_ticks; ++i) {
      tick();
      if (done()) return true;
    }
    return false;
  }

  BridgeChain<> chain_;
  const SystemConfig& config_ = chain_.config;
  ManualClock& clock_ = chain_.clock;
  can::testing::FakeCanEndpoint& plant_can_ = chain_.can.drives;
  BridgeNode& bridge_ = chain_.bridge;
  LcmBus plant_lcm_;
  CanPlantNode plant_;
};

TEST_F(CanPlantNodeTest, TheEmulatedDrivesArmUnderTheBridgeAndTheArmHangsOnZeroTorque) {
  bridge_.arm(clock_.monotonicNs());
  ASSERT_TRUE(tickUntil([&] { return bridge_.state() == BridgeState::Armed; }, 2000)) << bridge_.message();
  // No controller: the bridge feeds the watchdogs with zero torque, and the arm, stretched along +x, falls.
  const double q1_before = plant_.arm().measured().position_rad[0];
  for (int i = 0; i < 300; ++i) tick();
  EXPECT_EQ(bridge_.state(), BridgeState::Armed) << bridge_.message();
  EXPECT_LT(plant_.arm().measured().position_rad[0], q1_before - 0.01) << "gravity pulls joint 1 down";
  for (int j = 0; j < kNumJoints; ++j) EXPECT_EQ(plant_.arm().appliedTorque()[j], 0.0);
}

class SilentDriveTest : public CanPlantNodeTest {
 protected:
  SilentDriveTest() : CanPlantNodeTest(CanPlantOptions{false, 1, 0.5}) {}
};

TEST_F(SilentDriveTest, ADriveThatGoesSilentFaultsTheBridgeNamingIt) {
  bridge_.arm(clock_.monotonicNs());
  ASSERT_TRUE(tickUntil([&] { return bridge_.state() == BridgeState::Armed; }, 400)) << bridge_.message();
  ASSERT_TRUE(tickUntil([&] { return bridge_.state() == BridgeState::Fault; }, 1000)) << bridge_.message();
  EXPECT_NE(bridge_.message().find("node 2 (joint 2) went silent"), std::string::npos) << bridge_.message();
  // It went silent 0.5 s after the plant's start; the bridge took the encoder timeout to tell.
  EXPECT_GE(clock_.monotonicNs() - 1'000'000'000, 500 * kMs + static_cast<int64_t>(config_.bridge.encoder_timeout_ms) * kMs);
}

}  // namespace
}  // namespace arm::test
