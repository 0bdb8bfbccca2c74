// The MotionController plays an excitation (identification), closed over the simulated arm in-process on both
// models (the lecture's, and the physical arm's rigid body under computed torque): the reference is the Fourier
// sample with its derivatives as feed-forward; pause brakes and resume plays on along it; stop brakes to rest and
// drops it; the speed override slows it; after its duration the arm holds at q_start; an interruption drops it.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "excitation_fixture.hpp"
#include "motion_controller_test_support.hpp"

#ifndef ARM_PHYSICAL_CONFIG
#error "ARM_PHYSICAL_CONFIG must be the path of config/physical-arm.toml"
#endif

namespace arm {
namespace {

enum class PlayedOn { Lecture, PhysicalArm };

const JointVector kExcitationStart{0.3, -0.6, 0.2};

SystemConfig excitationConfigOf(PlayedOn model) { return model == PlayedOn::Lecture ? defaults() : loadConfigFile(ARM_PHYSICAL_CONFIG); }

double jointGap(const JointVector& a, const JointVector& b) { return (a - b).cwiseAbs().maxCoeff(); }

class Excitation : public ::testing::TestWithParam<PlayedOn> {
 protected:
  Excitation() : config_(excitationConfigOf(GetParam())), sim_(config_, kExcitationStart), excitation_(test::smallExcitation(kExcitationStart)) {
    sim_.run(0.05);
    // Held there by a joint target: at rest on its start, not sagging from it.
    EXPECT_TRUE(controller().setJointTarget(kExcitationStart, 1).accepted);
    EXPECT_GT(sim_.runUntilHolding(5.0), 0.0);
  }
  MotionController& controller() { return sim_.controller(); }
  double dt() const { return config_.loop.period_s(); }
  void start() {
    const TargetDecision d = controller().setExcitation(excitation_, 7);
    ASSERT_TRUE(d.accepted) << d.message;
    EXPECT_EQ(controller().targetKind(), TargetKind::Excitation);
    EXPECT_EQ(controller().mode(), ControllerMode::Moving);
  }
  // The reference is the trajectory's point at the controller's own time tau.
  ::testing::AssertionResult onTrajectory() {
    const double tau = controller().trajectoryTime();
    const JointVector want = tau >= excitation_.duration_s() ? kExcitationStart : excitation_.sample(tau).position_rad;
    const double off = jointGap(controller().qRef(), want);
    if (off < 1e-12) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "q_ref is " << off << " rad off the trajectory at tau " << tau;
  }

  SystemConfig config_;
  Sim sim_;
  FourierTrajectory excitation_;
};

TEST_P(Excitation, TheReferenceIsTheFourierSampleAndItsDerivatives) {
  start();
  const bool feed_forward = GetParam() == PlayedOn::PhysicalArm;
  double max_error = 0.0;
  for (int k = 1; k * dt() < excitation_.duration_s() - 1e-9; ++k) {
    sim_.step();
    const FourierSample s = excitation_.sample(k * dt());  // at full rate tau is the time since it started
    const JointReference& ref = controller().reference();
    ASSERT_LT(jointGap(ref.position_rad, s.position_rad), 1e-9) << "tick " << k;
    if (feed_forward) {
      ASSERT_LT(jointGap(ref.velocity_rad_s, s.velocity_rad_s), 1e-9) << "tick " << k;
      ASSERT_LT(jointGap(ref.acceleration_rad_s2, s.acceleration_rad_s2), 1e-9) << "tick " << k;
    }
    EXPECT_NEAR(controller().trajectoryProgress(), k * dt() / excitation_.duration_s(), 1e-9);
    max_error = std::max(max_error, jointGap(ref.position_rad, sim_.q()));
  }
  // Measured: 3.3e-4 rad on the physical arm (computed torque, a tick of delay), 5.3e-3 rad under the lecture's
  // cascade (no feed-forward).
  std::cout << "excitation tracking error: " << max_error << " rad\n";
  EXPECT_LT(max_error, GetParam() == PlayedOn::PhysicalArm ? 1e-3 : 1.5e-2);
}

TEST_P(Excitation, AfterItsDurationTheArmHoldsAtQStart) {
  start();
  const double took = sim_.runUntilHolding(excitation_.duration_s() + 5.0);
  ASSERT_GT(took, 0.0) << "mode " << toString(controller().mode());
  EXPECT_GE(took, excitation_.duration_s() - 1e-9);
  EXPECT_EQ(controller().targetKind(), TargetKind::Excitation) << "reached: it stays the target";
  EXPECT_DOUBLE_EQ(controller().trajectoryProgress(), 1.0);
  EXPECT_EQ(controller().qRef(), kExcitationStart);
  EXPECT_LE(jointGap(sim_.q(), kExcitationStart), config_.controller.reached.angle_rad);
  sim_.run(1.0);
  EXPECT_LE(jointGap(sim_.q(), kExcitationStart), config_.controller.reached.angle_rad) << "and it stays there";
}

TEST_P(Excitation, PauseBrakesAlongItAndResumePlaysOn) {
  start();
  sim_.run(3.0);
  controller().pause();
  double braking = 0.0;
  while (controller().motionState() != MotionState::Paused && braking < 5.0) {
    sim_.step();
    braking += dt();
    ASSERT_TRUE(onTrajectory());
  }
  ASSERT_EQ(controller().motionState(), MotionState::Paused);
  const double paused_at = controller().trajectoryTime();
  EXPECT_GT(paused_at, 3.0);
  sim_.run(1.0);
  EXPECT_EQ(controller().trajectoryTime(), paused_at) << "paused: tau stands still";
  EXPECT_EQ(controller().targetKind(), TargetKind::Excitation) << "the pause keeps it";
  EXPECT_LT(sim_.w().cwiseAbs().maxCoeff(), 0.02);
  EXPECT_EQ(controller().resume(), "resuming along the same path");
  sim_.run(1.0);  // the rate ramps back up at the trajectory's acceleration over its top speed: 0.5 a second
  EXPECT_GT(controller().trajectoryTime(), paused_at + 0.1);
  EXPECT_TRUE(onTrajectory());
  ASSERT_GT(sim_.runUntilHolding(excitation_.duration_s()), 0.0);
  EXPECT_EQ(controller().targetKind(), TargetKind::Excitation);
  EXPECT_LE(jointGap(sim_.q(), kExcitationStart), config_.controller.reached.angle_rad);
}

TEST_P(Excitation, StopBrakesToRestAndDropsIt) {
  start();
  sim_.run(4.0);
  const double speed = excitation_.sample(controller().trajectoryTime()).velocity_rad_s.cwiseAbs().maxCoeff();
  EXPECT_EQ(controller().stop(), "stopping: braking along the path");
  double braking = 0.0;
  while (controller().mode() == ControllerMode::Moving && braking < 5.0) {
    sim_.step();
    braking += dt();
    if (controller().mode() == ControllerMode::Moving) {
      ASSERT_TRUE(onTrajectory());
    }
  }
  EXPECT_EQ(controller().mode(), ControllerMode::Holding);
  EXPECT_EQ(controller().targetKind(), TargetKind::None) << "a stop drops it";
  EXPECT_EQ(controller().targetsDropped(), 0) << "a stop is not a drop";
  // The fastest joint slows at the joint trajectory's deceleration (0.5 rad/s^2): not much longer than that.
  EXPECT_LT(braking, 2.0 * speed / config_.controller.joint_trajectory.deceleration + 0.1) << "speed " << speed;
  const JointVector held = controller().qRef();
  sim_.run(1.0);
  EXPECT_EQ(controller().qRef(), held);
  EXPECT_LT(jointGap(sim_.q(), held), 0.01);
  EXPECT_LT(sim_.w().cwiseAbs().maxCoeff(), 0.01);
}

TEST_P(Excitation, TheSpeedOverrideSlowsIt) {
  ASSERT_TRUE(controller().setSpeedOverride(0.5).accepted);
  start();
  const double took = sim_.runUntilHolding(3.0 * excitation_.duration_s());
  ASSERT_GT(took, 0.0);
  EXPECT_GE(took, 2.0 * excitation_.duration_s() - 1e-6);
  EXPECT_LT(took, 2.0 * excitation_.duration_s() + 1.0);
}

TEST_P(Excitation, NotFollowedHalfWayItIsDroppedWithItsReason) {
  start();
  sim_.run(2.0);
  sim_.setFollowed(false);
  sim_.run(0.02);
  sim_.setFollowed(true);
  sim_.run(0.01);
  EXPECT_EQ(controller().targetKind(), TargetKind::None);
  EXPECT_EQ(controller().targetsDropped(), 1);
  EXPECT_TRUE(contains(controller().dropReason(), "not played again from the middle")) << controller().dropReason();
  EXPECT_EQ(controller().mode(), ControllerMode::Holding);
}

TEST_P(Excitation, AFaultHalfWayDropsIt) {
  start();
  sim_.run(2.0);
  controller().enterFault();
  sim_.run(0.01);
  EXPECT_EQ(controller().targetKind(), TargetKind::None);
  EXPECT_EQ(controller().targetsDropped(), 1);
  EXPECT_EQ(controller().mode(), ControllerMode::Holding);
}

INSTANTIATE_TEST_SUITE_P(BothModels, Excitation, ::testing::Values(PlayedOn::Lecture, PlayedOn::PhysicalArm),
                         [](const ::testing::TestParamInfo<PlayedOn>& played) {
                           return played.param == PlayedOn::Lecture ? "Lecture" : "PhysicalArm";
                         });

}  // namespace
}  // namespace arm
