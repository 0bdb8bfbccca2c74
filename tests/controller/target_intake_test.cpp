// TargetIntake on its own, over a MotionController and no LCM: the one sequence that pose targets, joint targets,
// programs and excitations go through (wait for the first state, repeats, refusals and their codes, the stop and
// pause of the same wake-up), run once for each kind.
#include <arm/joint_target_t.hpp>
#include <arm/pose_target_t.hpp>
#include <arm/program_move_t.hpp>
#include <arm/program_t.hpp>
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "arm_config/config.hpp"
#include "excitation_fixture.hpp"
#include "excitation_message.hpp"
#include "target_intake.hpp"

namespace arm {
namespace {

template <class Message>
std::vector<uint8_t> encoded(const Message& m) {
  std::vector<uint8_t> bytes(static_cast<size_t>(m.getEncodedSize()));
  m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

// A reachable target of `kind`, as it arrives on its channel.
std::vector<uint8_t> targetBytes(TargetKind kind, int64_t utime) {
  if (kind == TargetKind::Pose) {
    arm::pose_target_t t{};
    t.utime = utime;
    t.x = 0.3;
    t.y = 0.1;
    t.alpha = 0.5;
    t.elbow = arm::pose_target_t::ELBOW_DEFAULT;
    return encoded(t);
  }
  if (kind == TargetKind::Joint) {
    arm::joint_target_t t{};
    t.utime = utime;
    t.num_joints = 3;
    t.position = {0.5, -0.5, 0.2};
    return encoded(t);
  }
  if (kind == TargetKind::Excitation) {  // from where firstState() leaves the arm
    return encoded(armctl::toExcitationMessage(test::smallExcitation(JointVector::Zero()), "identify", utime));
  }
  arm::program_t p{};
  p.utime = utime;
  p.name = "one move";
  arm::program_move_t m{};
  m.kind = arm::program_move_t::POSE;
  m.target[0] = 0.3;
  m.target[1] = 0.1;
  m.target[2] = 0.5;
  m.elbow = arm::pose_target_t::ELBOW_DEFAULT;
  m.speed = 1.0;
  p.moves = {m};
  p.num_moves = 1;
  return encoded(p);
}

class TargetIntakeSequence : public ::testing::TestWithParam<TargetKind> {
 protected:
  TargetIntakeSequence()
      : controller_(motionControllerConfig(parseConfig("", "defaults"))),
        intake_(Channels::withPrefix(""), controller_, drops_) {}

  void firstState() {
    const JointVector zero = JointVector::Zero();
    controller_.update(zero, zero, zero, true, 0.0);
  }
  TargetIntake::Outcome take(int64_t utime, int64_t recv_utime, bool stale = false, Reflex reflex = Reflex::None) {
    const std::vector<uint8_t> bytes = targetBytes(GetParam(), utime);
    return intake_.take(GetParam(), bytes.data(), bytes.size(), recv_utime, 0, stale, reflex);
  }

  MotionController controller_;
  DropReporter drops_;
  TargetIntake intake_;
};

TEST_P(TargetIntakeSequence, WaitsForTheFirstStateThenIsTakenAsIfItCameThen) {
  EXPECT_EQ(take(100, 1), TargetIntake::Outcome::Nothing);
  EXPECT_TRUE(intake_.hasDeferred());
  EXPECT_EQ(controller_.targetKind(), TargetKind::None);
  firstState();
  ASSERT_EQ(intake_.replayDeferred(0), TargetIntake::Outcome::Decided);
  EXPECT_TRUE(intake_.decision().accepted) << describe(intake_.decision(), "ARM_STATE");
  EXPECT_EQ(intake_.decision().kind, GetParam());
  EXPECT_EQ(controller_.targetKind(), GetParam());
  EXPECT_EQ(controller_.targetId(), 100);
  EXPECT_FALSE(intake_.hasDeferred());
  EXPECT_EQ(intake_.accepted(), 1);
}

TEST_P(TargetIntakeSequence, ARepeatIsAnsweredAndNotDecidedAgain) {
  firstState();
  ASSERT_EQ(take(100, 1), TargetIntake::Outcome::Decided);
  EXPECT_EQ(take(100, 2), TargetIntake::Outcome::Repeat);
  EXPECT_EQ(intake_.accepted(), 1);
  EXPECT_EQ(intake_.rejected(), 0);
}

TEST_P(TargetIntakeSequence, AnOlderUtimeIsRefusedNamingTheNewest) {
  firstState();
  ASSERT_EQ(take(200, 1), TargetIntake::Outcome::Decided);
  ASSERT_EQ(take(150, 2), TargetIntake::Outcome::Decided);
  const TargetDecisionRecord& d = intake_.decision();
  EXPECT_FALSE(d.accepted);
  EXPECT_EQ(d.refusal, Refusal::NotIncreasing);
  EXPECT_EQ(d.detail, 200);
  EXPECT_NE(describe(d, "ARM_STATE").find("utime 150 is older than the newest target's (200)"), std::string::npos)
      << describe(d, "ARM_STATE");
  EXPECT_EQ(intake_.lastRejectedId(), 150);
  EXPECT_EQ(drops_.counters().not_increasing, 1);
  EXPECT_EQ(take(150, 3), TargetIntake::Outcome::Repeat) << "a copy of the refused one is answered again";
  EXPECT_EQ(controller_.targetId(), 200);
}

TEST_P(TargetIntakeSequence, WhileTheStateIsStaleItIsRefused) {
  firstState();
  controller_.enterFault();
  ASSERT_EQ(take(100, 1, /*stale=*/true), TargetIntake::Outcome::Decided);
  EXPECT_EQ(intake_.decision().refusal, Refusal::StateStale);
  EXPECT_EQ(describe(intake_.decision(), "ARM_STATE"),
            "the controller is in fault (stale ARM_STATE): no target until states come again");
  EXPECT_FALSE(intake_.hasDeferred());
}

TEST_P(TargetIntakeSequence, WhileAReflexIsLatchedItIsRefusedNamingTheReflex) {
  firstState();
  ASSERT_EQ(take(100, 1, false, Reflex::Collision), TargetIntake::Outcome::Decided);
  EXPECT_FALSE(intake_.decision().accepted);
  EXPECT_EQ(intake_.decision().refusal, Refusal::ReflexLatched);
  EXPECT_EQ(describe(intake_.decision(), "ARM_STATE"),
            "the collision reflex stopped the arm: no target until it is recovered (armctl recover)");
  EXPECT_EQ(controller_.targetKind(), TargetKind::None);
  ASSERT_EQ(take(101, 2), TargetIntake::Outcome::Decided) << "recovered: the next one is taken";
  EXPECT_TRUE(intake_.decision().accepted);
}

TEST_P(TargetIntakeSequence, OneThatCameBeforeAStopOfTheSameWakeUpIsRefused) {
  firstState();
  intake_.startWake();
  intake_.noteStop(/*recv_utime=*/50);
  ASSERT_EQ(take(100, 50), TargetIntake::Outcome::Decided) << "the same microsecond: the stop wins";
  EXPECT_EQ(intake_.decision().refusal, Refusal::SupersededByStop);
  EXPECT_EQ(controller_.targetKind(), TargetKind::None);
  ASSERT_EQ(take(101, 51), TargetIntake::Outcome::Decided) << "one after the stop is taken";
  EXPECT_TRUE(intake_.decision().accepted);
  intake_.startWake();  // the next wake-up's targets are not ordered against that stop
  ASSERT_EQ(take(102, 10), TargetIntake::Outcome::Decided);
  EXPECT_TRUE(intake_.decision().accepted);
}

TEST_P(TargetIntakeSequence, APauseAfterItInTheSameWakeUpAppliesToIt) {
  firstState();
  intake_.startWake();
  intake_.notePauseOrResume(/*pause=*/true, /*recv_utime=*/60);
  ASSERT_EQ(take(100, 70), TargetIntake::Outcome::Decided);
  EXPECT_FALSE(intake_.pauseDue()) << "a pause before it was for the target it replaces";
  ASSERT_EQ(take(101, 60), TargetIntake::Outcome::Decided);
  EXPECT_TRUE(intake_.pauseDue());
}

TEST_P(TargetIntakeSequence, AStopDropsTheOneWaitingAndItsCopies) {
  EXPECT_EQ(take(100, 1), TargetIntake::Outcome::Nothing);
  EXPECT_TRUE(intake_.dropDeferred());
  EXPECT_FALSE(intake_.hasDeferred());
  firstState();
  EXPECT_EQ(take(100, 2), TargetIntake::Outcome::Repeat) << "a copy sent again must not start after the stop";
  EXPECT_EQ(controller_.targetKind(), TargetKind::None);
}

TEST_P(TargetIntakeSequence, BytesThatDoNotDecodeAreDroppedAndCounted) {
  firstState();
  std::vector<uint8_t> bytes = targetBytes(GetParam(), 100);
  bytes.pop_back();
  EXPECT_EQ(intake_.take(GetParam(), bytes.data(), bytes.size(), 1, 0, false), TargetIntake::Outcome::Nothing);
  EXPECT_EQ(drops_.counters().undecodable, 1);
  EXPECT_EQ(intake_.accepted() + intake_.rejected(), 0);
}

INSTANTIATE_TEST_SUITE_P(EveryKind, TargetIntakeSequence,
                         ::testing::Values(TargetKind::Pose, TargetKind::Joint, TargetKind::Program,
                                           TargetKind::Excitation),
                         [](const ::testing::TestParamInfo<TargetKind>& info) {
                           return std::string(targetKindName(info.param));
                         });

TEST(TargetIntake, CheckRefusalsAreCodesWithTheirWords) {
  MotionController controller(motionControllerConfig(parseConfig("", "defaults")));
  DropReporter drops;
  TargetIntake intake(Channels::withPrefix(""), controller, drops);
  const JointVector zero = JointVector::Zero();
  controller.update(zero, zero, zero, true, 0.0);
  arm::joint_target_t wrong{};
  wrong.utime = 5;
  wrong.num_joints = 2;
  wrong.position = {0.1, 0.2};
  const std::vector<uint8_t> bytes = encoded(wrong);
  ASSERT_EQ(intake.take(TargetKind::Joint, bytes.data(), bytes.size(), 1, 0, false), TargetIntake::Outcome::Decided);
  EXPECT_EQ(intake.decision().refusal, Refusal::WrongSize);
  EXPECT_EQ(describe(intake.decision(), "ARM_STATE"), "joint target has num_joints 2, expected 3");
  arm::pose_target_t elbow{};
  elbow.utime = 6;
  elbow.x = 0.3;
  elbow.elbow = 9;
  const std::vector<uint8_t> pose = encoded(elbow);
  ASSERT_EQ(intake.take(TargetKind::Pose, pose.data(), pose.size(), 2, 0, false), TargetIntake::Outcome::Decided);
  EXPECT_EQ(intake.decision().refusal, Refusal::UnknownElbow);
  EXPECT_EQ(describe(intake.decision(), "ARM_STATE"),
            "pose target elbow 9 is not one of ELBOW_DEFAULT (0), ELBOW_UP (1), ELBOW_DOWN (2), ELBOW_NEAREST (3)");
  EXPECT_EQ(intake.rejected(), 2);
}

}  // namespace
}  // namespace arm
