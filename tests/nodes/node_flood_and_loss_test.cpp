// Garbage on every channel, and links that lose a tenth of the messages, against the plant and the controller
// in-process: deterministic floods and losses (seeded), so the counters can be checked to the message.
#include <gtest/gtest.h>

#include <random>

#include "hostile_messages.hpp"
#include "in_process_arm.hpp"

namespace arm::test {
namespace {

const JointVector kTarget(0.6, 0.9, -0.7);

TEST(NodeFloodAndLoss, GarbageOnEveryChannelIsCountedAndTheArmStillReachesItsTarget) {
  InProcessArm arm(/*lockstep=*/true);
  arm.startController();
  ASSERT_TRUE(arm.tickUntil([&] { return arm.seen().has_status && arm.seen().has_plant_status; }));
  const arm::controller_status_t controller_before = arm.status();
  const arm::plant_status_t plant_before = arm.plantStatus();
  std::mt19937 rng(20260505);
  const auto fixed = garbageOnEveryChannel(arm.channels(), rng);
  const Bytes huge(200'000, 0x5A);
  int64_t published = 0;
  const auto flood = [&](int tick) {
    for (const auto& [channel, bytes] : fixed) arm.publishAsIntruder(channel, bytes);
    for (const auto& bytes : garbageStates(arm.state(), rng)) arm.publishAsIntruder(arm.channels().state, bytes);
    if (tick % 50 == 0) {  // messages far beyond any of ours
      arm.publishAsIntruder(arm.channels().state, huge);
      arm.publishAsIntruder(arm.channels().command, huge);
    }
    published += static_cast<int64_t>(fixed.size()) + 10;
  };
  for (int i = 0; i < 300; ++i) {
    flood(i);
    arm.tick();
  }
  // Sent in the flood, and the move runs while the flood goes on.
  const int64_t id = arm.sendJointTarget(kTarget);
  for (int i = 0; i < 500; ++i) {
    flood(i);
    arm.tick();
  }
  EXPECT_EQ(arm.status().target_utime, id);
  EXPECT_LT(arm.status().trajectory_progress, 1.0) << "the move was still running in the flood";
  std::printf("garbage flood: %lld messages in 800 ticks\n", static_cast<long long>(published));
  ASSERT_TRUE(arm.tickUntil([&] { return arm.targetSettled(id); })) << arm.status().message;
  EXPECT_EQ(arm.status().mode, "holding");
  EXPECT_EQ(arm.status().target_utime, id) << "the flood must not replace or drop the target";
  const auto& c = arm.status();
  EXPECT_GT(c.dropped_undecodable, controller_before.dropped_undecodable);
  EXPECT_GT(c.dropped_wrong_size, controller_before.dropped_wrong_size);
  EXPECT_GT(c.dropped_non_finite, controller_before.dropped_non_finite);
  EXPECT_GT(c.dropped_out_of_range, controller_before.dropped_out_of_range);
  EXPECT_GT(c.dropped_not_increasing, controller_before.dropped_not_increasing);
  EXPECT_EQ(c.state_timeouts, 0) << "bad states never hide the good ones";
  const auto& p = arm.plantStatus();
  EXPECT_GT(p.dropped_undecodable, plant_before.dropped_undecodable);
  EXPECT_GT(p.dropped_wrong_size, plant_before.dropped_wrong_size);
  EXPECT_GT(p.dropped_non_finite, plant_before.dropped_non_finite);
  EXPECT_GT(p.dropped_out_of_range, plant_before.dropped_out_of_range);
  // None of it looked like a second controller, and the link was never lost.
  EXPECT_EQ(p.command_conflicts, 0) << p.message;
  EXPECT_EQ(p.command_timeouts, 0);
  EXPECT_EQ(p.command_link, "active");
}

// Loses a seeded tenth of what goes over one link, and counts it.
struct LossyLink {
  std::mt19937 rng;
  int64_t dropped = 0;
  int64_t passed = 0;
  explicit LossyLink(uint32_t seed) : rng(seed) {}
  NodeNetwork::LossFilter filter() {
    return [this](const std::string&) {
      const bool lost = std::uniform_real_distribution<double>(0.0, 1.0)(rng) < 0.1;
      (lost ? dropped : passed) += 1;
      return lost;
    };
  }
};

TEST(NodeFloodAndLoss, TenPercentLossShowsAsSeqGapsInFreeRunningAndTheTargetIsReached) {
  InProcessArm arm(/*lockstep=*/false);
  arm.startController();
  LossyLink states(7), commands(8);
  arm.network().setLoss("plant", "controller0", states.filter());
  arm.network().setLoss("controller0", "plant", commands.filter());
  const int64_t id = arm.sendJointTarget(kTarget);
  ASSERT_TRUE(arm.tickUntil([&] { return arm.targetSettled(id); })) << arm.status().message;
  EXPECT_EQ(arm.status().mode, "holding");
  arm.ticks(200);
  EXPECT_NEAR(static_cast<double>(states.dropped) / static_cast<double>(states.dropped + states.passed), 0.1, 0.02);
  // Every lost state is a gap in the controller's seq; every lost command a gap in the plant's (a lost state
  // gets no command, which is no gap: the controller counts its own commands). Only losses at the very end,
  // with no message after them yet, are not seen. A lossy link is one controller, not two.
  arm.controller()->publishStatus(arm.now());
  arm.plant().publishStatus(arm.now());
  arm.network().setLoss("plant", "controller0", nullptr);
  arm.network().setLoss("controller0", "plant", nullptr);
  arm.tick();
  const auto& c = arm.status();
  const auto& p = arm.plantStatus();
  EXPECT_GT(states.dropped, 100);
  EXPECT_LE(c.states_lost, states.dropped);
  EXPECT_GE(c.states_lost, states.dropped - 3);
  EXPECT_LE(p.commands_lost, commands.dropped);
  EXPECT_GE(p.commands_lost, commands.dropped - 3);
  EXPECT_EQ(p.command_conflicts, 0);
  EXPECT_EQ(p.command_timeouts, 0);
}

TEST(NodeFloodAndLoss, TenPercentLossInLockstepIsResentWithTheSameSeqAndTheTargetIsReached) {
  // A lost state or command: the plant resends the same state (every 5 ms here), the controller gives the same
  // answer again. Nothing is skipped, so neither side may count a gap or a second controller.
  InProcessArm arm(/*lockstep=*/true, "[plant]\nlockstep_resend_ms = 5.0\n");
  arm.startController();
  LossyLink states(7), commands(8);
  arm.network().setLoss("plant", "controller0", states.filter());
  arm.network().setLoss("controller0", "plant", commands.filter());
  const int64_t id = arm.sendJointTarget(kTarget);
  ASSERT_TRUE(arm.tickUntil([&] { return arm.targetSettled(id); }, 40'000)) << arm.status().message;
  EXPECT_GT(states.dropped, 100);
  EXPECT_GT(commands.dropped, 100);
  EXPECT_EQ(arm.status().states_lost, 0);
  EXPECT_EQ(arm.plantStatus().commands_lost, 0);
  EXPECT_EQ(arm.plantStatus().command_conflicts, 0);
}

}  // namespace
}  // namespace arm::test
