// Each way an excitation is refused before anything moves, with its reason in words: through the TargetIntake for
// what the message itself gets wrong (NaN, harmonics 0 or 9, periods, frequency, duration), and the
// MotionController for the limits, the rest at its start, and the arm not at its start.
#include <arm/excitation_t.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "arm_config/config.hpp"
#include "excitation_fixture.hpp"
#include "excitation_from_message.hpp"
#include "excitation_message.hpp"
#include "target_intake.hpp"

namespace arm {
namespace {

const JointVector kRefusalStart{0.3, -0.6, 0.2};

bool says(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

arm::excitation_t messageOf(const FourierTrajectory& t, int64_t utime) {
  return armctl::toExcitationMessage(t, "identify", utime);
}

class ExcitationRefusal : public ::testing::Test {
 protected:
  ExcitationRefusal() : ExcitationRefusal(motionControllerConfig(parseConfig("", "defaults"))) {}
  explicit ExcitationRefusal(const MotionControllerConfig& config)
      : controller_(config), intake_(Channels::withPrefix(""), controller_, drops_) {
    const JointVector zero = JointVector::Zero();
    controller_.update(kRefusalStart, zero, zero, true, 0.0);
  }
  // The message's decision, in the words the status shows.
  std::string refusalOf(const arm::excitation_t& m) {
    std::vector<uint8_t> bytes(static_cast<size_t>(m.getEncodedSize()));
    m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    EXPECT_EQ(intake_.take(TargetKind::Excitation, bytes.data(), bytes.size(), ++recv_, 0, false),
              TargetIntake::Outcome::Decided);
    EXPECT_FALSE(intake_.decision().accepted);
    EXPECT_EQ(controller_.targetKind(), TargetKind::None) << "nothing moves";
    return describe(intake_.decision(), "ARM_STATE");
  }

  MotionController controller_;
  DropReporter drops_;
  TargetIntake intake_;
  int64_t recv_ = 0;
};

TEST_F(ExcitationRefusal, AGoodOneIsTakenWithItsName) {
  const arm::excitation_t m = messageOf(test::smallExcitation(kRefusalStart), 10);
  std::vector<uint8_t> bytes(static_cast<size_t>(m.getEncodedSize()));
  m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  ASSERT_EQ(intake_.take(TargetKind::Excitation, bytes.data(), bytes.size(), 1, 0, false),
            TargetIntake::Outcome::Decided);
  EXPECT_TRUE(intake_.decision().accepted) << describe(intake_.decision(), "ARM_STATE");
  EXPECT_EQ(describe(intake_.decision(), "ARM_STATE"), "excitation of 3 harmonics at 0.1 Hz, 1 periods, 10.0 s at full speed");
  EXPECT_EQ(intake_.programName(), "identify");
  EXPECT_EQ(controller_.targetKind(), TargetKind::Excitation);
  EXPECT_EQ(controller_.targetJoints(), kRefusalStart);
}

TEST_F(ExcitationRefusal, NotFinite) {
  arm::excitation_t m = messageOf(test::smallExcitation(kRefusalStart), 10);
  m.b[2][1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(refusalOf(m), "the excitation has a value not finite (NaN or Inf)");
  m = messageOf(test::smallExcitation(kRefusalStart), 11);
  m.q_start[0] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(refusalOf(m), "the excitation has a value not finite (NaN or Inf)");
  EXPECT_EQ(drops_.counters().non_finite, 2);
}

TEST_F(ExcitationRefusal, HarmonicsZeroOrNine) {
  arm::excitation_t m = messageOf(test::smallExcitation(kRefusalStart), 10);
  m.harmonics = 0;
  EXPECT_EQ(refusalOf(m), "the excitation has 0 harmonics: 1 to 8");
  m.utime = 11;
  m.harmonics = 9;
  EXPECT_EQ(refusalOf(m), "the excitation has 9 harmonics: 1 to 8");
}

TEST_F(ExcitationRefusal, PeriodsFrequencyAndDuration) {
  arm::excitation_t m = messageOf(test::smallExcitation(kRefusalStart), 10);
  m.periods = 0;
  EXPECT_EQ(refusalOf(m), "the excitation has 0 periods: at least 1");
  m = messageOf(test::smallExcitation(kRefusalStart), 11);
  m.base_frequency_hz = 0.0;
  EXPECT_EQ(refusalOf(m), "the excitation's base frequency 0 Hz must be > 0 and at most 1");
  m = messageOf(test::smallExcitation(kRefusalStart), 20);
  m.base_frequency_hz = 1e160;  // (l w)^2 would overflow to a NaN acceleration at t = 0
  EXPECT_EQ(refusalOf(m), "the excitation's base frequency 1e+160 Hz must be > 0 and at most 1");
  m = messageOf(test::smallExcitation(kRefusalStart), 21);
  m.periods = 61;  // 610 s at 0.1 Hz
  EXPECT_EQ(refusalOf(m), "the excitation lasts 610 s: at most 600");
  m = messageOf(test::smallExcitation(kRefusalStart), -3);
  EXPECT_EQ(refusalOf(m), "excitation utime -3: it must be > 0 (the sender's clock, us)");
}

TEST_F(ExcitationRefusal, NotAtItsStart) {
  const JointVector elsewhere{0.32, -0.6, 0.2};
  const TargetDecision d = controller_.setExcitation(test::smallExcitation(elsewhere), 10);
  EXPECT_FALSE(d.accepted);
  EXPECT_TRUE(says(d.message, "move to the excitation's start first: joint target 0.320000 -0.600000 0.200000 rad"))
      << d.message;
  EXPECT_EQ(controller_.targetKind(), TargetKind::None);
  EXPECT_TRUE(controller_.setExcitation(test::smallExcitation(JointVector{0.305, -0.6, 0.2}), 11).accepted)
      << "within 0.01 rad";
}

TEST_F(ExcitationRefusal, NotAtRestAtItsStart) {
  FourierTrajectory t = test::smallExcitation(kRefusalStart);
  t.a[1][0] += 0.01;  // q'(0) of joint 2: 0.01 * 2 pi 0.1 rad/s
  const TargetDecision d = controller_.setExcitation(t, 10);
  EXPECT_FALSE(d.accepted);
  EXPECT_TRUE(says(d.message, "the excitation does not start at rest")) << d.message;
}

// The decision of a controller with `config`, the arm at rest at the excitation's start.
TargetDecision decisionOn(const MotionControllerConfig& config) {
  MotionController controller(config);
  const JointVector zero = JointVector::Zero();
  controller.update(kRefusalStart, zero, zero, true, 0.0);
  const TargetDecision d = controller.setExcitation(test::smallExcitation(kRefusalStart), 10);
  EXPECT_EQ(controller.targetKind(), TargetKind::None);
  return d;
}

MotionControllerConfig defaults() { return motionControllerConfig(parseConfig("", "defaults")); }

TEST(ExcitationLimits, TooFastForTheControllersVelocityLimit) {
  MotionControllerConfig c = defaults();
  c.motion.joint_control.velocity_max_rad_s[1] = 0.05;
  const TargetDecision d = decisionOn(c);
  EXPECT_FALSE(d.accepted);
  EXPECT_TRUE(says(d.message, "the excitation is too fast: joint 2 reaches")) << d.message;
  EXPECT_TRUE(says(d.message, "its velocity limit is 0.0500")) << d.message;
}

TEST(ExcitationLimits, TooFastForTheArmsVelocityLimit) {
  MotionControllerConfig c = defaults();
  c.limits.velocity_max_rad_s[2] = 0.04;
  const TargetDecision d = decisionOn(c);
  EXPECT_FALSE(d.accepted);
  EXPECT_TRUE(says(d.message, "the excitation is too fast: joint 3 reaches")) << d.message;
  EXPECT_TRUE(says(d.message, "its velocity limit is 0.0400")) << d.message;
}

TEST(ExcitationLimits, NeedsMoreTorqueThanTheLimit) {
  MotionControllerConfig c = defaults();
  // Holding the lecture's arm against gravity takes more than this on joint 1.
  c.motion.joint_control.velocity.torque_max_Nm[0] = 0.5;
  const TargetDecision d = decisionOn(c);
  EXPECT_FALSE(d.accepted);
  EXPECT_TRUE(says(d.message, "the excitation needs too much torque: joint 1 needs")) << d.message;
  EXPECT_TRUE(says(d.message, "its limit is 0.5000 (controller.torque_limit_Nm)")) << d.message;
}

TEST(ExcitationLimits, ThePeakTorqueIsTheModelsAlongTheTrajectory) {
  // At rest at the start the torque is gravity's; the peak over the period is at least that.
  const MotionControllerConfig c = defaults();
  const FourierTrajectory t = test::smallExcitation(kRefusalStart);
  const JointVector peak = peakModelTorque(t, c.dynamics, 512);
  const auto model = makeDynamicsModel(c.dynamics);
  const JointVector hold = model->motionBias(kRefusalStart, JointVector::Zero()).cwiseAbs();
  for (int j = 0; j < 3; ++j) EXPECT_GE(peak[j], hold[j] - 1e-12) << "joint " << j + 1;
  EXPECT_GT(peak.maxCoeff(), 0.0);
}

TEST(ExcitationLimits, OutsideTheJointLimits) {
  MotionControllerConfig c = motionControllerConfig(parseConfig("", "defaults"));
  c.limits.min_rad[1] = -0.7;  // joint 2 swings about 0.3 rad around -0.6
  const TargetDecision d = decisionOn(c);
  EXPECT_FALSE(d.accepted);
  EXPECT_TRUE(says(d.message, "the excitation leaves joint 2's limits: it reaches")) << d.message;
  EXPECT_TRUE(says(d.message, "the limit is -0.7000")) << d.message;
}

}  // namespace
}  // namespace arm
