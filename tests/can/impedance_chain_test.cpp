// Drive-side impedance end to end, in-process, on both protocols: a controller's ARM_COMMAND with stiffness and
// damping, through a real BridgeNode, frames on a fake CAN bus, the plant's emulated drives (ODrive's position
// cascade, or MIT mode's law) and the simulated arm. The command holds a pose with the seed model's gravity fed
// forward, so the arm must come to rest on the reference itself.
#include <arm/joint_command_t.hpp>
#include <arm/joint_state_t.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "arm_lcm/message_conversions.hpp"
#include "drive_chain.hpp"

namespace arm::test {
namespace {

class ImpedanceChainTest : public ::testing::TestWithParam<const char*> {
 protected:
  // The controller: holds q_ref with the drives' impedance and the seed model's gravity, M L g cos q_ref.
  ActuatorCommand hold() const {
    const SeedModelConfig& p = config_.dynamics.seed;
    const JointVector mass(p.link2_mass_kg + p.link3_mass_kg + p.end_mass_kg, p.link3_mass_kg + p.end_mass_kg,
                           p.end_mass_kg);
    ActuatorCommand c;
    c.position_ref_rad = q_ref_;
    c.stiffness_Nm_rad = JointVector(40.0, 20.0, 2.0);
    c.damping_Nm_s_rad = JointVector(4.0, 2.0, 0.2);
    for (int i = 0; i < kNumJoints; ++i) {
      const auto j = static_cast<size_t>(i);
      c.torque_Nm[i] = mass[i] * p.link_lengths_m[j] * p.gravity_m_s2 * std::cos(q_ref_[i]);
    }
    return c;
  }

  void tick() {
    chain_.tick([this] {
      if (!state_ || state_->seq == answered_) return;  // the newest state, answered at once
      answered_ = state_->seq;
      ASSERT_TRUE(chain_.publishCommand(state_->seq, hold()));
    });
  }

  DriveChain chain_{GetParam(), "impedance_chain_test.toml"};
  const SystemConfig& config_ = chain_.config();
  BridgeNode& bridge_ = chain_.bridge();
  std::optional<arm::joint_state_t>& state_ = chain_.listener.state;
  int64_t answered_ = -1;
  JointVector q_ref_{0.5, -0.8, 0.3};
};

TEST_P(ImpedanceChainTest, TheDrivesHoldTheReferenceTheControllerSent) {
  bridge_.arm(chain_.chain.clock.monotonicNs());
  for (int i = 0; i < 2000 && bridge_.state() != BridgeState::Armed; ++i) tick();
  ASSERT_EQ(bridge_.state(), BridgeState::Armed) << bridge_.message();
  for (int i = 0; i < 4000; ++i) tick();
  ASSERT_EQ(bridge_.state(), BridgeState::Armed) << bridge_.message();
  const JointState& truth = chain_.truth();
  for (int j = 0; j < kNumJoints; ++j) {
    // Within the codecs' resolution: MIT's 16-bit position and 12-bit torque steps over the stiffness.
    EXPECT_NEAR(truth.position_rad[j], q_ref_[j], 5e-3) << GetParam() << ", joint " << j + 1;
    EXPECT_NEAR(truth.velocity_rad_s[j], 0.0, 1e-3) << GetParam() << ", joint " << j + 1;
  }
  EXPECT_EQ(bridge_.gate().counters().received, chain_.command_seq);
}

INSTANTIATE_TEST_SUITE_P(BothProtocols, ImpedanceChainTest, ::testing::Values("odrive", "mit"));

}  // namespace
}  // namespace arm::test
