// The operator's layer in the controller, closed over the simulated arm in-process on both models (the lecture's,
// and the rigid body under computed torque): stop brakes along the path within the braking distance and holds
// there; pause and resume keep to the same path; the speed override scales a move's duration by its inverse without
// a jump in the reference.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "motion_controller_test_support.hpp"

#ifndef ARM_PHYSICAL_CONFIG
#error "ARM_PHYSICAL_CONFIG must be the path of config/physical-arm.toml"
#endif

namespace arm {
namespace {

enum class Model { Lecture, PhysicalArm };

SystemConfig configOf(Model model) {
  return model == Model::Lecture ? defaults() : loadConfigFile(ARM_PHYSICAL_CONFIG);
}

// Distance from a point to the segment start-goal, in the path's own space.
double offLine(const Eigen::Vector3d& p, const Eigen::Vector3d& start, const Eigen::Vector3d& goal) {
  const Eigen::Vector3d d = goal - start;
  const double f = std::clamp((p - start).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (p - (start + f * d)).norm();
}

// The reference's speed and its largest change between ticks, in the path's space (joint space here).
struct ReferenceWatch {
  JointVector last = JointVector::Zero();
  double last_speed = 0.0;
  double max_speed_step = 0.0;
  double max_step_at = 0.0;  // in samples
  int samples = 0;
  void add(const JointVector& q_ref, double dt) {
    const double speed = samples > 0 ? (q_ref - last).norm() / dt : 0.0;
    if (samples > 1 && std::abs(speed - last_speed) > max_speed_step) {
      max_speed_step = std::abs(speed - last_speed);
      max_step_at = samples;
    }
    last = q_ref;
    last_speed = speed;
    ++samples;
  }
};

class OperatorLayer : public ::testing::TestWithParam<Model> {
 protected:
  OperatorLayer() : config_(configOf(GetParam())), sim_(config_) { sim_.run(0.05); }
  MotionController& controller() { return sim_.controller(); }
  double dt() const { return config_.loop.period_s(); }

  SystemConfig config_;
  Sim sim_;
};

// 0.5 rad/s^2 to 1 rad/s takes 2 s and 1 rad: this joint move of 5.2 rad cruises from 2 s to 4.2 s.
const JointVector kFarJoints{3.0, 3.0, 3.0};

TEST_P(OperatorLayer, StopFromFullSpeedEndsWithinTheBrakingDistanceAndHoldsThere) {
  ASSERT_TRUE(controller().setJointTarget(kFarJoints, 1).accepted);
  sim_.run(2.2);
  ASSERT_EQ(controller().motionState(), MotionState::Running);
  const JointVector at_stop = controller().qRef();
  ReferenceWatch watch;
  watch.add(controller().qRef(), dt());
  sim_.run(dt());
  watch.add(controller().qRef(), dt());
  const double v0 = watch.last_speed;
  ASSERT_NEAR(v0, 1.0, 1e-6) << "not at full speed when the stop came";

  EXPECT_NE(controller().stop().find("stopping"), std::string::npos);
  EXPECT_EQ(controller().motionState(), MotionState::Stopping);
  int ticks = 0;
  while (controller().mode() == ControllerMode::Moving && ticks < 10'000) {
    sim_.step();
    watch.add(controller().qRef(), dt());
    ++ticks;
  }
  ASSERT_EQ(controller().mode(), ControllerMode::Holding);
  EXPECT_EQ(controller().targetKind(), TargetKind::None) << "a stop drops the target";
  const double braking = TrapezoidalProfile::brakingDistance(v0, config_.controller.joint_trajectory);
  const double travelled = (controller().qRef() - at_stop).norm();
  EXPECT_LE(travelled, braking + v0 * dt() + 1e-9);  // the tick before the stop came moved too
  EXPECT_GE(travelled, braking - v0 * dt());         // at the deceleration: not a jump to rest
  EXPECT_NEAR(ticks * dt(), v0 / config_.controller.joint_trajectory.deceleration, 3 * dt());
  // The reference's speed falls at the deceleration, without a jump.
  EXPECT_LE(watch.max_speed_step, config_.controller.joint_trajectory.deceleration * dt() * 1.01 + 1e-9);

  const JointVector held = controller().qRef();
  sim_.run(2.0);
  EXPECT_EQ(controller().qRef(), held);
  EXPECT_LT((sim_.q() - held).cwiseAbs().maxCoeff(), config_.controller.reached.angle_rad);
  EXPECT_LT(sim_.w().cwiseAbs().maxCoeff(), config_.controller.reached.velocity_rad_s);
}

TEST_P(OperatorLayer, PauseAndResumeKeepToTheSameLineAndReachTheTarget) {
  ASSERT_TRUE(controller().setPoseTarget(kReachable, ElbowChoice::Default, 1).accepted);
  ASSERT_EQ(controller().pathSpace(), PathSpace::Pose);
  const Eigen::Vector3d start = controller().trajectory().start();  // the measured pose, encoder and all
  const Eigen::Vector3d goal = controller().trajectory().goal();
  double worst_off_line = 0.0;
  sim_.observe([&] {
    const Pose2d ref = forwardKinematics(config_.geometry, controller().qRef());
    worst_off_line = std::max(worst_off_line, offLine(ref.asVector(), start, goal));
  });
  sim_.run(0.3);
  EXPECT_NE(controller().pause().find("pausing"), std::string::npos);
  EXPECT_EQ(controller().motionState(), MotionState::Pausing);
  sim_.run(1.0);
  ASSERT_EQ(controller().motionState(), MotionState::Paused);
  EXPECT_EQ(controller().mode(), ControllerMode::Moving) << "a paused move is still the active move";
  const double paused_progress = controller().trajectoryProgress();
  EXPECT_GT(paused_progress, 0.05);
  EXPECT_LT(paused_progress, 0.95);
  const JointVector paused_ref = controller().qRef();
  sim_.run(1.0);
  EXPECT_EQ(controller().qRef(), paused_ref) << "the reference stands still while paused";
  EXPECT_LT((sim_.q() - paused_ref).cwiseAbs().maxCoeff(), 2e-3);

  EXPECT_EQ(controller().resume(), "resuming along the same path");
  ASSERT_GT(sim_.runUntilHolding(10.0), 0.0);
  EXPECT_TRUE(poseNear(sim_.pose(), kReachable, 1e-3, 2e-3));
  EXPECT_EQ(controller().targetKind(), TargetKind::Pose);
  EXPECT_LT(worst_off_line, 1e-9) << "the reference left the line";
}

TEST_P(OperatorLayer, AnOverrideScalesTheMovesDurationByItsInverse) {
  // The time at which the reference reaches the end of the line, at 100 % and at 25 % from the start.
  auto timeToEnd = [&](Sim& sim) {
    const double t0 = sim.time();
    while (sim.controller().trajectoryProgress() < 1.0 && sim.time() - t0 < 60.0) sim.step();
    return sim.time() - t0;
  };
  ASSERT_TRUE(controller().setPoseTarget(kReachable, ElbowChoice::Default, 1).accepted);
  const double full = timeToEnd(sim_);
  const double planned = controller().trajectory().duration_s();
  EXPECT_NEAR(full, planned, 1.5 * dt());

  Sim slow(config_);
  slow.run(0.05);
  ASSERT_TRUE(slow.controller().setSpeedOverride(0.25).accepted);
  ASSERT_TRUE(slow.controller().setPoseTarget(kReachable, ElbowChoice::Default, 1).accepted);
  EXPECT_NEAR(timeToEnd(slow), 4.0 * planned, 1.5 * dt());
  EXPECT_EQ(slow.controller().speedOverride(), 0.25);
  ASSERT_GT(slow.runUntilHolding(10.0), 0.0);
  EXPECT_TRUE(poseNear(slow.pose(), kReachable, 1e-3, 2e-3));
}

TEST_P(OperatorLayer, AnOverrideChangedMidMoveKeepsTheReferencesVelocityContinuous) {
  ASSERT_TRUE(controller().setJointTarget(kFarJoints, 1).accepted);
  ReferenceWatch watch;
  sim_.observe([&] { watch.add(controller().qRef(), dt()); });
  sim_.run(2.2);  // cruising at 1 rad/s
  ASSERT_TRUE(controller().setSpeedOverride(0.3).accepted);
  sim_.run(2.0);  // a ramp of 0.7 at dec / v_max = 0.5 per second takes 1.4 s
  EXPECT_NEAR(controller().speedRate(), 0.3, 1e-12);
  EXPECT_NEAR(watch.last_speed, 0.3, 1e-6);
  ASSERT_TRUE(controller().setSpeedOverride(1.0).accepted);
  ASSERT_GT(sim_.runUntilHolding(20.0), 0.0);
  EXPECT_LT((sim_.q() - kFarJoints).cwiseAbs().maxCoeff(), config_.controller.reached.angle_rad);
  // Through both changes and the profile's own ramps the speed changed by at most the limits' rates per tick.
  const ProfileLimits& lim = config_.controller.joint_trajectory;
  EXPECT_LE(watch.max_speed_step, std::max(lim.acceleration, lim.deceleration) * dt() * 1.01 + 1e-9)
      << "at tick " << watch.max_step_at;
  EXPECT_FALSE(controller().setSpeedOverride(0.0).accepted);
  EXPECT_FALSE(controller().setSpeedOverride(1.5).accepted);
  EXPECT_EQ(controller().speedOverride(), 1.0);
}

TEST_P(OperatorLayer, StopOnAnIdleArmIsANoOpThatStillAnswers) {
  const JointVector ref = controller().qRef();
  EXPECT_EQ(controller().stop(), "stop: nothing is moving (mode idle)");
  EXPECT_EQ(controller().pause(), "pause: nothing is moving (mode idle)");
  EXPECT_EQ(controller().resume(), "resume: nothing is paused");
  sim_.run(0.5);
  EXPECT_EQ(controller().mode(), ControllerMode::Idle);
  EXPECT_EQ(controller().qRef(), ref);
}

TEST_P(OperatorLayer, StopWhilePausedHoldsAtOnceAndANewTargetRunsUnpaused) {
  ASSERT_TRUE(controller().setJointTarget(kFarJoints, 1).accepted);
  sim_.run(1.0);
  controller().pause();
  sim_.run(2.0);
  ASSERT_EQ(controller().motionState(), MotionState::Paused);
  const JointVector paused_ref = controller().qRef();
  EXPECT_EQ(controller().stop(), "stopped: the arm was at rest; the target is dropped");
  EXPECT_EQ(controller().mode(), ControllerMode::Holding);
  sim_.run(1.0);
  EXPECT_EQ(controller().qRef(), paused_ref);

  // Paused again, then a new target: it runs at once, from where the arm is.
  ASSERT_TRUE(controller().setJointTarget(kFarJoints, 2).accepted);
  sim_.run(0.5);
  controller().pause();
  ASSERT_TRUE(controller().setJointTarget({0.5, 0.2, 0.0}, 3).accepted);
  EXPECT_EQ(controller().motionState(), MotionState::Running);
  ASSERT_GT(sim_.runUntilHolding(20.0), 0.0);
  EXPECT_LT((sim_.q() - JointVector(0.5, 0.2, 0.0)).cwiseAbs().maxCoeff(), config_.controller.reached.angle_rad);
}

TEST_P(OperatorLayer, AStopDuringAFaultIsNotUndoneWhenStatesReturn) {
  ASSERT_TRUE(controller().setJointTarget(kFarJoints, 1).accepted);
  sim_.run(0.5);
  controller().enterFault();
  EXPECT_EQ(controller().stop(), "stopped: the target is dropped");
  EXPECT_EQ(controller().mode(), ControllerMode::Fault);
  sim_.run(3.0);  // states again: the arm holds where it is instead of going on to the old target
  EXPECT_EQ(controller().mode(), ControllerMode::Holding);
  EXPECT_EQ(controller().targetKind(), TargetKind::None);
  EXPECT_LT(sim_.q()[0], 0.3);
}

TEST_P(OperatorLayer, APauseDuringAFaultKeepsTheArmWhereItIsUntilResumed) {
  ASSERT_TRUE(controller().setJointTarget(kFarJoints, 1).accepted);
  sim_.run(0.5);
  controller().enterFault();
  controller().pause();
  sim_.run(2.0);
  EXPECT_EQ(controller().motionState(), MotionState::Paused);
  EXPECT_LT(sim_.q()[0], 0.3);
  controller().resume();
  ASSERT_GT(sim_.runUntilHolding(20.0), 0.0);
  EXPECT_LT((sim_.q() - kFarJoints).cwiseAbs().maxCoeff(), config_.controller.reached.angle_rad);
}

INSTANTIATE_TEST_SUITE_P(BothModels, OperatorLayer, ::testing::Values(Model::Lecture, Model::PhysicalArm),
                         [](const auto& param_info) { return param_info.param == Model::Lecture ? "Lecture" : "PhysicalArm"; });

}  // namespace
}  // namespace arm
