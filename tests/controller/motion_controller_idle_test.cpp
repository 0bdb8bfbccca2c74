// MotionController before its first state and without a target, closed over the seed model in-process: targets
// refused, the arm held where it is, and the modes' names.
#include "motion_controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "closed_loop_sim.hpp"
#include "motion_controller_test_support.hpp"

namespace arm {
namespace {

TEST(MotionController, RejectsTargetsBeforeAnyState) {
  MotionController controller(motionControllerConfig(defaults()));
  EXPECT_FALSE(controller.hasState());
  const TargetDecision pose = controller.setPoseTarget(kReachable, ElbowChoice::Default, 7);
  EXPECT_FALSE(pose.accepted);
  EXPECT_TRUE(contains(pose.message, "ARM_STATE")) << pose.message;
  const TargetDecision joint = controller.setJointTarget({0.1, -0.2, 0.3}, 8);
  EXPECT_FALSE(joint.accepted);
  EXPECT_FALSE(joint.message.empty());
  EXPECT_EQ(controller.targetKind(), TargetKind::None);
  EXPECT_EQ(controller.targetId(), 0);
  EXPECT_EQ(controller.mode(), ControllerMode::Idle);

  // One state later the same target is fine.
  controller.update(JointVector::Zero(), JointVector::Zero(), JointVector::Zero(), true, 0.0);
  EXPECT_TRUE(controller.hasState());
  EXPECT_TRUE(controller.setPoseTarget(kReachable, ElbowChoice::Default, 7).accepted);
  EXPECT_EQ(controller.targetId(), 7);
}

TEST(MotionController, IdleHoldsTheArmUpFromTheStretchedStart) {
  Sim sim(defaults());
  double worst = 0.0;
  sim.observe([&] { worst = std::max(worst, sim.q().cwiseAbs().maxCoeff()); });
  sim.run(2.0);
  EXPECT_EQ(sim.controller().mode(), ControllerMode::Idle);
  EXPECT_EQ(sim.controller().targetKind(), TargetKind::None);
  EXPECT_EQ(sim.controller().qRef(), JointVector::Zero());
  EXPECT_LT(worst, 0.01) << "the arm sagged by " << worst << " rad";
  EXPECT_LT(sim.w().cwiseAbs().maxCoeff(), 1e-3);
}

TEST(MotionController, IdleHoldsTheFirstMeasuredPosition) {
  const JointVector q0{0.4, -0.9, 0.6};
  Sim sim(defaults(), q0);
  double worst = 0.0;
  sim.observe([&] { worst = std::max(worst, (sim.q() - q0).cwiseAbs().maxCoeff()); });
  sim.run(2.0);
  EXPECT_EQ(sim.controller().mode(), ControllerMode::Idle);
  EXPECT_EQ(sim.controller().qRef(), q0);
  EXPECT_LT(worst, 0.01) << "the arm moved by " << worst << " rad";
}

// The logic's modes; the status's own, with "rejected", are tested with the status writer.
TEST(MotionController, ModeNamesAreTheContractsWords) {
  EXPECT_STREQ(toString(ControllerMode::Idle), "idle");
  EXPECT_STREQ(toString(ControllerMode::Moving), "moving");
  EXPECT_STREQ(toString(ControllerMode::Holding), "holding");
  EXPECT_STREQ(toString(ControllerMode::Fault), "fault");
}

}  // namespace
}  // namespace arm
