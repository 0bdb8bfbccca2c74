// The reactions (reflex_reaction.hpp) and the guard around the supervisor (reflex_guard.hpp), on explicit states:
// which reaction each reflex calls for, what each commands the drives, the hold that latches at rest, the retract's
// way back, a stop that escalates, a collision that supersedes the reflex it caused, and the recovery's refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "arm_math/rigid_body_model.hpp"
#include "reflex_guard.hpp"

namespace arm {
namespace {

// The lecture's arm as a rigid body (config/physical-arm.toml's), with its friction.
RigidBodyParams armParams() {
  RigidBodyParams p;
  p.viscous_Nm_s_rad = {0.032, 0.032, 0.00032};
  p.coulomb_Nm = {0.02, 0.02, 0.0005};
  return p;
}

TEST(ReflexReaction, EachReflexCallsForTheReactionOfItsCause) {
  EXPECT_EQ(reactionFor(Reflex::FollowingError, CollisionReaction::Float), Reaction::Stop);
  EXPECT_EQ(reactionFor(Reflex::TorqueSaturation, CollisionReaction::Float), Reaction::Stop);
  for (const Reflex r : {Reflex::JointVelocity, Reflex::JointLimit, Reflex::Oscillation, Reflex::LoopDelay}) {
    EXPECT_EQ(reactionFor(r, CollisionReaction::Retract), Reaction::Hold) << reflexName(r);
  }
  EXPECT_EQ(reactionFor(Reflex::Collision, CollisionReaction::Float), Reaction::Float);
  EXPECT_EQ(reactionFor(Reflex::Collision, CollisionReaction::Retract), Reaction::Retract);
  EXPECT_STREQ(reactionName(Reaction::Hold), "hold");
  EXPECT_STREQ(reactionName(Reaction::Retract), "retract");
}

TEST(ReflexReaction, FloatCompensatesGravityAndFrictionAndLeavesTheDampingToTheDrives) {
  const RigidBodyModel model(armParams(), 0.001, 4);
  ReactionConfig config;
  ReflexReaction reaction(config, model, ArmGeometry{}, 0.001);
  const JointVector q(0.3, -0.4, 0.5);
  const JointVector w(0.5, -0.2, 0.1);
  reaction.start(Reaction::Float, q, w);
  ASSERT_TRUE(reaction.overridesLaw());
  const ActuatorCommand& c = reaction.command();
  const JointVector expected = model.motionBias(q, JointVector::Zero()) + model.friction(w);
  EXPECT_TRUE(c.torque_Nm.isApprox(expected, 1e-12));
  EXPECT_EQ(c.stiffness_Nm_rad, JointVector::Zero()) << "nothing pulls the arm anywhere";
  EXPECT_EQ(c.velocity_ref_rad_s, JointVector::Zero());
  for (int i = 0; i < kNumJoints; ++i) {
    EXPECT_DOUBLE_EQ(c.damping_Nm_s_rad[i], config.damping_per_s * model.massMatrix(q)(i, i));
  }
}

TEST(ReflexReaction, HoldDampsUntilAtRestThenHoldsWhereTheArmCameToRest) {
  const RigidBodyModel model(armParams(), 0.001, 4);
  ReactionConfig config;
  config.rest_time_s = 0.01;
  ReflexReaction reaction(config, model, ArmGeometry{}, 0.001);
  JointVector q(0.1, 0.2, 0.3);
  reaction.start(Reaction::Hold, q, JointVector::Constant(2.0));
  EXPECT_EQ(reaction.command().stiffness_Nm_rad, JointVector::Zero()) << "moving: damping only";
  for (int i = 0; i < 5; ++i) reaction.update(q, JointVector::Constant(1.0));
  q = JointVector(0.15, 0.25, 0.35);
  for (int i = 0; i < 10; ++i) reaction.update(q, JointVector::Constant(0.01));
  EXPECT_FALSE(reaction.atRest()) << "at rest for 10 ticks: the limit";
  EXPECT_EQ(reaction.command().stiffness_Nm_rad, JointVector::Zero());
  reaction.update(q, JointVector::Constant(0.01));
  ASSERT_TRUE(reaction.atRest());
  EXPECT_GT(reaction.command().stiffness_Nm_rad.minCoeff(), 0.0);
  EXPECT_EQ(reaction.command().position_ref_rad, q);
  // Pushed away from there, it holds the same point.
  reaction.update(q + JointVector::Constant(0.05), JointVector::Zero());
  EXPECT_EQ(reaction.command().position_ref_rad, q);
  EXPECT_TRUE(reaction.command().torque_Nm.isApprox(model.motionBias(q + JointVector::Constant(0.05), JointVector::Zero()),
                                                    1e-12))
      << "gravity at the measured position";
}

TEST(ReflexReaction, RetractGoesBackAlongTheTrackByItsDistanceThenHolds) {
  const RigidBodyModel model(armParams(), 0.001, 4);
  ReactionConfig config;
  config.retract_m = 0.01;
  config.retract_time_s = 0.1;
  const ArmGeometry geometry;
  ReflexReaction reaction(config, model, geometry, 0.001);
  // The track: joint 1 turning at 1 rad/s for 0.1 s; the tool (0.4 m out) moves 0.4 mm a tick.
  JointVector q = JointVector::Zero();
  for (int i = 0; i < 100; ++i) {
    reaction.record(q);
    q[0] += 0.001;
  }
  reaction.start(Reaction::Retract, q, JointVector::Zero());
  for (int i = 0; i < 100; ++i) reaction.update(q, JointVector::Zero());
  const JointVector back = reaction.command().position_ref_rad;
  const Pose2d from = forwardKinematics(geometry, q);
  const Pose2d to = forwardKinematics(geometry, back);
  const double distance = std::hypot(to.x - from.x, to.y - from.y);
  EXPECT_GE(distance, config.retract_m);
  EXPECT_LT(distance, config.retract_m + 0.0005) << "the first recorded point that far, not the oldest";
  EXPECT_LT(back[0], q[0]) << "back where it came from";
  EXPECT_EQ(reaction.command().velocity_ref_rad_s, JointVector::Zero()) << "arrived: held";
  EXPECT_GT(reaction.command().stiffness_Nm_rad.minCoeff(), 0.0);
}

TEST(ReflexReaction, AStopNotAtRestInTimeIsTakenOverByTheHold) {
  const RigidBodyModel model(armParams(), 0.001, 4);
  ReactionConfig config;
  config.stop_timeout_s = 0.05;
  ReflexReaction reaction(config, model, ArmGeometry{}, 0.001);
  const JointVector q = JointVector::Zero();
  reaction.start(Reaction::Stop, q, JointVector::Constant(1.0));
  EXPECT_FALSE(reaction.overridesLaw()) << "a category-2 stop is the main law's";
  for (int i = 0; i < 49; ++i) reaction.update(q, JointVector::Constant(1.0));
  EXPECT_EQ(reaction.reaction(), Reaction::Stop);
  reaction.update(q, JointVector::Constant(1.0));
  reaction.update(q, JointVector::Constant(1.0));
  EXPECT_EQ(reaction.reaction(), Reaction::Hold);
  EXPECT_TRUE(reaction.escalated());
  EXPECT_TRUE(reaction.overridesLaw());
}

TEST(ReflexReaction, GainsAndTimesThatAreNotPositiveAreRefused) {
  const RigidBodyModel model(armParams(), 0.001, 4);
  for (const auto& broken : {ReactionConfig{.damping_per_s = 0.0}, ReactionConfig{.rest_time_s = -1.0},
                             ReactionConfig{.retract_m = 0.0}}) {
    EXPECT_THROW(ReflexReaction(broken, model, ArmGeometry{}, 0.001), std::invalid_argument);
  }
}

// The guard on the rigid body held still: the states a plant would send, with their seqs and commands.
class Guarded : public ::testing::Test {
 protected:
  Guarded() : controller_(config()), guard_(settings(), config(), 0) {}

  static MotionControllerConfig config() {
    MotionControllerConfig c;
    c.dynamics.model = DynamicsModelKind::RigidBody;
    c.dynamics.rigid_body = armParams();
    c.limits.velocity_max_rad_s = JointVector::Constant(4.0);
    return c;
  }
  // A velocity that jumps with no torque to make it reads as an impact to the observer: out of its way here.
  static ReflexSettings settings() {
    ReflexSettings s;
    s.supervision.contact_threshold_Nm.setConstant(1e9);
    s.supervision.collision_threshold_Nm.setConstant(1e9);
    return s;
  }
  // One state at q with velocity w and the torque that holds the arm there against gravity.
  // `peer_hold`: the plant or bridge holds the arm on its own reflex, and applies no command.
  ReflexGuard::Event state(const JointVector& q, const JointVector& w, bool peer_hold = false) {
    ObservedState s;
    s.position_rad = q;
    s.velocity_rad_s = w;
    s.seq = ++seq_;
    s.command_seq = seq_ > 1 && !peer_hold ? seq_ - 2 : -1;
    s.reflex_hold = peer_hold;
    s.utime = 1000 * seq_;
    const ReflexGuard::Event e = guard_.tick(controller_, s, true, static_cast<double>(seq_) * 0.001);
    guard_.sent(seq_ - 1, seq_);
    return e;
  }

  MotionController controller_;
  ReflexGuard guard_;
  int64_t seq_ = 0;
};

TEST_F(Guarded, AReflexLatchesWithItsTripUtimeAndRecoveryWaitsForRest) {
  const JointVector q(0.0, 0.5, 0.5);
  EXPECT_EQ(state(q, JointVector::Zero()), ReflexGuard::Event::None);
  EXPECT_EQ(guard_.recover(), Recovery::NothingToRecover);
  EXPECT_EQ(state(q, JointVector(0.0, 5.0, 0.0)), ReflexGuard::Event::Tripped);
  ASSERT_TRUE(guard_.latched());
  EXPECT_STREQ(reflexName(guard_.result().reflex), "joint_velocity");
  EXPECT_EQ(guard_.result().joint, 2);
  EXPECT_EQ(guard_.tripUtime(), 2000);
  EXPECT_EQ(guard_.reaction().reaction(), Reaction::Hold);
  EXPECT_TRUE(guard_.overridesLaw());
  EXPECT_EQ(&guard_.command(controller_), &guard_.command()) << "the reaction answers, not the main law";
  EXPECT_EQ(guard_.recover(), Recovery::StillMoving);
  EXPECT_DOUBLE_EQ(guard_.recoveryValue(), 5.0);
  EXPECT_TRUE(guard_.latched()) << "a refused recovery changes nothing";
  for (int i = 0; i < 50; ++i) state(q, JointVector(0.0, 0.01, 0.0));
  EXPECT_EQ(guard_.recover(), Recovery::StillMoving) << "slow for 50 states: the rest time (0.05 s), not beyond it";
  state(q, JointVector(0.0, 0.01, 0.0));
  EXPECT_EQ(guard_.recover(), Recovery::Recovered);
  EXPECT_FALSE(guard_.latched());
  EXPECT_FALSE(guard_.overridesLaw());
  EXPECT_EQ(guard_.tripUtime(), 0);
}

TEST_F(Guarded, APlantOrBridgeHoldingOnItsOwnReflexLatchesLoopDelayAndRecoveryWaitsUntilItLetsGo) {
  const JointVector q(0.0, 0.5, 0.5);
  for (int i = 0; i < 100; ++i) ASSERT_EQ(state(q, JointVector::Zero()), ReflexGuard::Event::None);
  EXPECT_EQ(state(q, JointVector::Zero(), /*peer_hold=*/true), ReflexGuard::Event::Tripped) << "on its first state";
  EXPECT_STREQ(reflexName(guard_.result().reflex), "loop_delay");
  EXPECT_TRUE(guard_.result().by_peer);
  EXPECT_EQ(guard_.result().joint, 0);
  EXPECT_EQ(guard_.reaction().reaction(), Reaction::Hold) << "its hold is ready for when the peer lets go";
  char text[320];
  const size_t n = describeReflex(guard_, text, sizeof text);
  EXPECT_EQ(std::string(text, n),
            "reflex loop_delay: the plant or bridge holds the arm, its commands too late (its status says more); "
            "reaction hold: no target until armctl recover");
  for (int i = 0; i < 100; ++i) state(q, JointVector::Zero(), true);
  EXPECT_EQ(guard_.recover(), Recovery::StillHeld) << "at rest, but still held";
  EXPECT_TRUE(guard_.latched());
  state(q, JointVector::Zero());  // it let go
  EXPECT_EQ(guard_.recover(), Recovery::Recovered);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(state(q, JointVector::Zero()), ReflexGuard::Event::None);
}

TEST_F(Guarded, TheLatchedReflexInWordsNamesItsJointValueThresholdAndReaction) {
  state(JointVector::Zero(), JointVector::Zero());
  state(JointVector::Zero(), JointVector(0.0, 0.0, -6.5));
  char text[320];
  const size_t n = describeReflex(guard_, text, sizeof text);
  EXPECT_EQ(std::string(text, n),
            "reflex joint_velocity on joint 3: -6.5 rad/s beyond -4 rad/s; reaction hold: no target until armctl "
            "recover");
  EXPECT_EQ(describeReflex(guard_, text, 10), 10u) << "cut at the capacity";
}

}  // namespace
}  // namespace arm
