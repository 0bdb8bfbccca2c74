// The bus load of each protocol at 1 kHz with three joints, as the bridge's own meter measures it over the fake
// bus, against the frames worked out by hand (bus_load.hpp: 47 + 8 n bits and worst-case stuffing per frame).
#include <cstdio>

#include "bridge_fixture.hpp"
#include "mit_fixture.hpp"

namespace arm::test {
namespace {

constexpr int kDlc4 = 47 + 32 + 16;  // 95 bits: Set_Input_Torque
constexpr int kDlc8 = 47 + 64 + 24;  // 135 bits: estimates, heartbeats, every MIT frame

TEST_F(BridgeTest, OdriveAtOneKilohertzLoadsTheBusWithATorqueAndAnEstimatePerJointEachTick) {
  armWithEmulator();
  command_ = JointVector(0.5, 0.25, 0.01);
  run(2100);
  const double load = bridge_.busLoad(now_);
  // Per tick, per joint: one torque frame and one estimate; heartbeats at 10 Hz.
  const double expected = (3 * 1000.0 * (kDlc4 + kDlc8) + 3 * 10.0 * kDlc8) / 1e6;
  std::printf("ODrive CAN Simple, 3 joints at 1 kHz: bus load %.1f %% of 1 Mbit/s (by hand %.1f %%)\n", 100 * load,
              100 * expected);
  EXPECT_NEAR(load, expected, 0.01);
}

TEST_F(MitBridgeTest, MitAtOneKilohertzLoadsTheBusWithACommandAndAReplyPerJointEachTick) {
  armAndWait();
  command_ = ActuatorCommand::pureTorque(JointVector(0.5, 0.25, 0.01));
  run(2100);
  const double load = bridge_.busLoad(now_);
  const double expected = 3 * 1000.0 * (kDlc8 + kDlc8) / 1e6;  // DLC 8 replies (CubeMars)
  std::printf("MIT mode, 3 joints at 1 kHz: bus load %.1f %% of 1 Mbit/s (by hand %.1f %%; with 6-byte replies "
              "%.1f %%)\n", 100 * load, 100 * expected, 100 * 3 * 1000.0 * (kDlc8 + 47 + 48 + 20) / 1e6);
  EXPECT_NEAR(load, expected, 0.01);
}

}  // namespace
}  // namespace arm::test
