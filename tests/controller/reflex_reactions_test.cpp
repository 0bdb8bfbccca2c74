// The reflexes with their reactions, closed in-process over the plant's simulated arm (guarded_sim.hpp): the
// physical arm (config/physical-arm.toml) runs into a wall and stops pushing; with ten ticks of actuation delay its
// main law turns unstable and the fallback brings it to rest; a controller starved of CPU trips loop_delay. Each
// run prints its figures.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "arm_math/angles.hpp"
#include "guarded_sim.hpp"

#ifndef ARM_PHYSICAL_CONFIG
#error "ARM_PHYSICAL_CONFIG must be the path of config/physical-arm.toml"
#endif

namespace arm {
namespace {

SystemConfig physicalConfig(double delay_us) {
  SystemConfig c = loadConfigFile(ARM_PHYSICAL_CONFIG);
  c.plant.deviations.actuation_delay_us = delay_us;
  return c;
}

// A wall across the tool's way from (0.30, 0.10) down to (0.30, -0.10): the line y = 0, free space above it.
WallObstacleConfig wallAcrossThePath() {
  WallObstacleConfig wall;
  wall.enabled = true;
  wall.point_m = {0.3, 0.0};
  wall.normal = {0.0, 1.0};
  return wall;
}

const Pose2d kAbove{0.30, 0.10, 0.0};

double physicalGain() { return physicalConfig(1000.0).controller.reflexes.supervision.observer.gain_per_s; }
const Pose2d kBeyondTheWall{0.30, -0.10, 0.0};

// Reaches `pose` with nothing tripping, or fails the test.
void reach(GuardedSim& sim, const Pose2d& pose, int64_t id) {
  ASSERT_TRUE(sim.controller().setPoseTarget(pose, ElbowChoice::Default, id).accepted);
  ASSERT_TRUE(sim.runUntil(10.0, [&] { return sim.controller().mode() == ControllerMode::Holding; }));
  ASSERT_FALSE(sim.guard().latched()) << reflexName(sim.guard().result().reflex);
}

struct CollisionRun {
  double first_contact_s = -1.0;
  double true_torque_over_twice_threshold_s = -1.0;  // some joint's true external torque above 2x its threshold
  double trip_s = -1.0;
  double peak_force_N = 0.0;
  double force_half_second_later_N = 0.0;
  double speed_half_second_later = 0.0;
};

CollisionRun runIntoTheWall(CollisionReaction reaction) {
  const SystemConfig config = physicalConfig(1000.0);  // one tick of actuation delay
  GuardedSimOptions options;
  options.q0 = {0.5, 0.0, 0.0};  // the tool at (0.35, 0.19), above the wall
  options.wall = wallAcrossThePath();
  options.reflexes = config.controller.reflexes;  // config/physical-arm.toml's thresholds
  options.reflexes.reaction.collision = reaction;
  GuardedSim sim(config, config, options);
  CollisionRun run;
  const JointVector threshold = options.reflexes.supervision.collision_threshold_Nm;
  sim.observe([&] {
    const WallContact& contact = sim.arm().contact();
    if (contact.force_N > 0.0 && run.first_contact_s < 0.0) run.first_contact_s = sim.time();
    if (run.true_torque_over_twice_threshold_s < 0.0 &&
        (contact.torque_Nm.cwiseAbs().array() > 2.0 * threshold.array()).any()) {
      run.true_torque_over_twice_threshold_s = sim.time();
    }
  });
  sim.run(0.05);
  reach(sim, kAbove, 1);
  EXPECT_EQ(sim.maxForceN(), 0.0) << "the wall is not on the way there";
  EXPECT_TRUE(sim.controller().setPoseTarget(kBeyondTheWall, ElbowChoice::Default, 2).accepted);
  EXPECT_TRUE(sim.runUntil(5.0, [&] { return sim.guard().latched(); }));
  sim.run(0.5);
  run.trip_s = sim.tripTime();  // the collision's, also when it took the place of a reflex it caused
  run.peak_force_N = sim.maxForceN();
  run.force_half_second_later_N = sim.forceN();
  run.speed_half_second_later = sim.speed();
  EXPECT_STREQ(reflexName(sim.guard().result().reflex), "collision")
      << "joint " << sim.guard().result().joint << " value " << sim.guard().result().value << " external "
      << sim.guard().result().external_torque_Nm.transpose();
  EXPECT_EQ(sim.controller().targetKind(), TargetKind::None) << "the target is dropped";

  // Recovery is taken once the contact is gone and the arm at rest; a move away from the wall then works.
  EXPECT_TRUE(sim.runUntil(2.0, [&] { return sim.guard().recover() == Recovery::Recovered; }));
  reach(sim, {0.25, 0.15, 0.3}, 3);
  std::printf("%-8s first contact %.3f s, true torque > 2x threshold %.3f s, tripped %.3f s; peak %.1f N; "
              "0.5 s later %.2f N, fastest joint %.4f rad/s\n",
              reaction == CollisionReaction::Float ? "float" : "retract", run.first_contact_s,
              run.true_torque_over_twice_threshold_s, run.trip_s, run.peak_force_N, run.force_half_second_later_N,
              run.speed_half_second_later);
  return run;
}

void expectTheCollisionStopsThePush(const CollisionRun& run, double observer_gain_per_s) {
  ASSERT_GT(run.first_contact_s, 0.0);
  ASSERT_GT(run.true_torque_over_twice_threshold_s, 0.0);
  // The observer follows r' = K (tau_ext - r): once the true torque is above twice the threshold (it only grows while
  // the arm pushes on), the estimate crosses the threshold within ln 2 / K, plus the tick that the torque field lags.
  EXPECT_LE(run.trip_s, run.true_torque_over_twice_threshold_s + std::log(2.0) / observer_gain_per_s + 0.002);
  EXPECT_GT(run.trip_s, run.first_contact_s);
  EXPECT_LT(run.peak_force_N, 40.0) << "without the reflex the controller pushes 134 N";
  EXPECT_LT(run.force_half_second_later_N, 10.0);
  EXPECT_LT(run.speed_half_second_later, ReactionConfig{}.rest_velocity_rad_s);
}

TEST(ReflexReactions, AWallAcrossThePathIsACollisionAndTheArmFloatsOffIt) {
  expectTheCollisionStopsThePush(runIntoTheWall(CollisionReaction::Float), physicalGain());
}

TEST(ReflexReactions, AWallAcrossThePathIsACollisionAndTheArmRetractsFromIt) {
  const CollisionRun run = runIntoTheWall(CollisionReaction::Retract);
  expectTheCollisionStopsThePush(run, physicalGain());
  EXPECT_EQ(run.force_half_second_later_N, 0.0) << "retracted off the wall";
}

// Ten ticks of actuation delay: four more than computed torque on this arm bears. It turns unstable; a reflex trips
// before any joint reaches 1.5 x its velocity limit, and the fallback brings the arm to rest.
TEST(ReflexReactions, TenTicksOfDelayTripAReflexBeforeTheArmRunsAwayAndItComesToRest) {
  const SystemConfig config = physicalConfig(10000.0);
  GuardedSimOptions options;
  options.q0 = {0.3, 0.5, -0.4};
  options.reflexes = config.controller.reflexes;
  GuardedSim sim(config, config, options);
  sim.run(0.05);
  ASSERT_TRUE(sim.controller().setPoseTarget({0.25, 0.15, 0.3}, ElbowChoice::Default, 1).accepted);
  ASSERT_TRUE(sim.runUntil(10.0, [&] { return sim.guard().latched(); })) << "nothing tripped";
  const double trip_s = sim.tripTime();
  const JointVector at_trip = sim.maxSpeed();
  sim.run(1.5);
  std::printf("tripped %s on joint %d (%.4g against %.4g) at %.3f s, reaction %s; fastest joint until then %.3f rad/s, "
              "after %.3f rad/s; 1.5 s later %.5f rad/s\n",
              reflexName(sim.guard().result().reflex), sim.guard().result().joint, sim.guard().result().value,
              sim.guard().result().threshold, trip_s, reactionName(sim.guard().reaction().reaction()),
              at_trip.maxCoeff(), sim.maxSpeed().maxCoeff(), sim.speed());
  EXPECT_TRUE((sim.maxSpeed().array() < 1.5 * config.limits.velocity_max_rad_s.array()).all());
  EXPECT_EQ(sim.guard().reaction().reaction(), Reaction::Hold) << "the fallback, not the law that failed";
  EXPECT_LT(sim.speed(), ReactionConfig{}.rest_velocity_rad_s);
  EXPECT_EQ(sim.guard().recover(), Recovery::Recovered);
}

// States answered later than the main law bears (a controller starved of CPU): loop_delay trips, and the fallback,
// which the drives close themselves, holds the arm.
TEST(ReflexReactions, AControllerAnsweringLateTripsLoopDelayAndTheFallbackHolds) {
  const SystemConfig config = physicalConfig(1000.0);
  const int tolerated = toleratedDelayTicks(config);
  GuardedSimOptions options;
  options.q0 = {0.3, 0.5, -0.4};
  options.reflexes = config.controller.reflexes;
  options.host_delay_ticks = tolerated + 3;
  GuardedSim sim(config, config, options);
  sim.run(0.05);
  ASSERT_TRUE(sim.controller().setPoseTarget({0.25, 0.15, 0.3}, ElbowChoice::Default, 1).accepted);
  ASSERT_TRUE(sim.runUntil(2.0, [&] { return sim.guard().latched(); })) << "nothing tripped";
  EXPECT_STREQ(reflexName(sim.guard().result().reflex), "loop_delay");
  EXPECT_EQ(sim.guard().result().joint, 0);
  const double trip_s = sim.tripTime();
  const double at_trip = sim.maxSpeed().maxCoeff();
  sim.run(1.5);
  std::printf("tolerated %d ticks, answering %d late: loop_delay at %.3f s; fastest joint until then %.3f rad/s, "
              "after %.3f rad/s; 1.5 s later %.5f rad/s\n",
              tolerated, options.host_delay_ticks, trip_s, at_trip, sim.maxSpeed().maxCoeff(), sim.speed());
  EXPECT_TRUE((sim.maxSpeed().array() < 1.5 * config.limits.velocity_max_rad_s.array()).all());
  EXPECT_LT(sim.speed(), ReactionConfig{}.rest_velocity_rad_s);
}

}  // namespace
}  // namespace arm
