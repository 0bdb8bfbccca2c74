// TimeScaling plays a timed line at the speed override and brakes it to rest: the duration it gives at each
// override, the braking distance, and the path speed's continuity through every change of rate.
#include "arm_math/time_scaling.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "arm_math/composite_path.hpp"

namespace arm::time_scaling_test {
namespace {

constexpr double kDt = 1e-3;
const ProfileLimits kLimits{1.0, 0.5, 0.5};

// A line in joint space long enough to cruise: 0.5 rad/s^2 up to 1 rad/s takes 2 s and 1 rad.
CompositePath longLine() {
  CompositePath path;
  path.add(PathPiece::line({0.0, 0.0, 0.0}, {4.0, 0.0, 0.0}), PieceRun{kLimits, 0, 0, 0.0});
  path.time();
  return path;
}

// Plays `line` tick by tick; `each(t, tau)` may change the scaling before every tick. Records the largest change of
// path speed between two ticks.
struct Player {
  const CompositePath& line;
  TimeScaling scaling;
  double t = 0.0;
  double tau = 0.0;
  double max_speed_step = 0.0;

  double speed() const { return line.sample(tau).velocity.norm() * scaling.rate(); }
  void tick() {
    const double before = speed();
    const PathSample now = line.sample(tau);
    tau += scaling.advance(kDt, now.velocity.norm(), now.acceleration, kLimits);
    t += kDt;
    max_speed_step = std::max(max_speed_step, std::abs(speed() - before));
  }
  // Ticks until the line's end (or a brake's rest); the time it took.
  double playToEnd(double max_s = 100.0) {
    while (tau < line.duration_s() && !scaling.atRest() && t < max_s) tick();
    return t;
  }
};

TEST(TimeScaling, AFullRateReplaysTheProfileUnchanged) {
  const CompositePath line = longLine();
  Player p{line, TimeScaling(1.0)};
  EXPECT_NEAR(p.playToEnd(), line.duration_s(), kDt);
  EXPECT_DOUBLE_EQ(p.scaling.rate(), 1.0);
}

TEST(TimeScaling, AnOverrideFromTheStartScalesTheWholeDurationByItsInverse) {
  const CompositePath line = longLine();
  for (const double r : {0.01, 0.25, 0.5, 0.8}) {
    Player p{line, TimeScaling(r)};
    p.scaling.restart();
    EXPECT_NEAR(p.playToEnd(1000.0), line.duration_s() / r, 1.5 * kDt) << "override " << r;  // whole ticks
    // Peak speed r v_max, acceleration r^2 a: the speed changes by at most r^2 a per tick.
    EXPECT_LE(p.max_speed_step, r * r * kLimits.acceleration * kDt + 1e-12) << "override " << r;
  }
}

TEST(TimeScaling, AChangeMidMoveRampsAndGivesTheExpectedDuration) {
  // At cruise (t = 2.5 s, tau = 2.5 s) the override drops to 50 %. The rate ramps down at dec / v_max = 0.5 per s:
  // 1 s, over which tau advances by the mean rate 0.75 s; the rest of the line then plays at half speed.
  const CompositePath line = longLine();
  Player p{line, TimeScaling(1.0)};
  while (p.t < 2.5 - kDt / 2) p.tick();
  ASSERT_TRUE(p.scaling.setOverride(0.5));
  const double remaining_tau = line.duration_s() - p.tau;
  const double expected = 2.5 + 1.0 + (remaining_tau - 0.75) / 0.5;
  EXPECT_NEAR(p.playToEnd(), expected, 2 * kDt);
  // At cruise the ramp adds v_max * d rate/dt = dec to the deceleration, no more: the speed never jumps.
  EXPECT_LE(p.max_speed_step, kLimits.deceleration * kDt + 1e-9);
}

TEST(TimeScaling, AChangeWhileThePathDeceleratesKeepsWithinTheDeceleration) {
  // At 50 % the path slows down from 8 s on, at a quarter of the deceleration. Dropping the override to 10 % at 8.5 s
  // adds the ramp's deceleration to the path's own: together they stay within the limit, and the rate gets there.
  const CompositePath line = longLine();
  Player p{line, TimeScaling(0.5)};
  p.scaling.restart();
  while (p.t < 8.5 - kDt / 2) p.tick();
  ASSERT_LT(line.sample(p.tau).acceleration, 0.0);
  p.max_speed_step = 0.0;
  ASSERT_TRUE(p.scaling.setOverride(0.1));
  while (p.scaling.rate() > 0.1 && p.tau < line.duration_s()) p.tick();
  EXPECT_EQ(p.scaling.rate(), 0.1) << "the override was reached before the line's end";
  p.playToEnd(1000.0);
  EXPECT_LE(p.max_speed_step, kLimits.deceleration * kDt * 1.001 + 1e-9);

  // At full rate the path already slows down at the full deceleration: a lower override waits, the speed keeps
  // within the limit.
  Player full{line, TimeScaling(1.0)};
  while (full.t < 4.5 - kDt / 2) full.tick();
  full.max_speed_step = 0.0;
  ASSERT_TRUE(full.scaling.setOverride(0.1));
  full.playToEnd();
  EXPECT_LE(full.max_speed_step, kLimits.deceleration * kDt * 1.001 + 1e-9);

  // And raising it while the path speeds up keeps within the acceleration.
  Player q{line, TimeScaling(0.3)};
  q.scaling.restart();
  while (q.t < 1.0) q.tick();
  q.max_speed_step = 0.0;
  ASSERT_TRUE(q.scaling.setOverride(1.0));
  while (q.t < 3.0) q.tick();
  EXPECT_GT(q.scaling.rate(), 0.3);
  EXPECT_LE(q.max_speed_step, kLimits.acceleration * kDt * 1.001 + 1e-9);
}

TEST(TimeScaling, BrakingFromCruiseStopsWithinTheBrakingDistance) {
  const CompositePath line = longLine();
  Player p{line, TimeScaling(1.0)};
  while (p.t < 2.5 - kDt / 2) p.tick();
  const double v0 = p.speed();
  ASSERT_NEAR(v0, 1.0, 1e-12);
  const double at_brake = line.sample(p.tau).point.x();
  const double t_brake = p.t;
  p.scaling.brake();
  p.playToEnd();
  ASSERT_TRUE(p.scaling.atRest());
  const double travelled = line.sample(p.tau).point.x() - at_brake;
  const double braking_distance = TrapezoidalProfile::brakingDistance(v0, kLimits);  // 1 rad
  EXPECT_LE(travelled, braking_distance + 1e-9);
  EXPECT_GE(travelled, braking_distance - v0 * kDt);  // at the deceleration, not faster
  EXPECT_NEAR(p.t - t_brake, v0 / kLimits.deceleration, 1.5 * kDt);
  EXPECT_LE(p.max_speed_step, kLimits.deceleration * kDt + 1e-9);
}

TEST(TimeScaling, BrakingWhileThePathAcceleratesNeverSpeedsUp) {
  const CompositePath line = longLine();
  Player p{line, TimeScaling(1.0)};
  while (p.t < 0.8 - kDt / 2) p.tick();  // accelerating at 0.5 rad/s^2
  p.scaling.brake();
  double last = p.speed();
  while (!p.scaling.atRest()) {
    p.tick();
    EXPECT_LE(p.speed(), last + 1e-12);
    last = p.speed();
  }
  EXPECT_EQ(p.speed(), 0.0);
}

TEST(TimeScaling, ReleaseRampsBackToTheOverrideFromRest) {
  const CompositePath line = longLine();
  Player p{line, TimeScaling(1.0)};
  while (p.t < 2.5 - kDt / 2) p.tick();
  p.scaling.brake();
  p.playToEnd();
  const double paused_tau = p.tau;
  for (int i = 0; i < 500; ++i) p.tick();  // paused: the path's time stands still
  EXPECT_EQ(p.tau, paused_tau);
  p.scaling.release();
  const double t_release = p.t;
  while (p.scaling.rate() < 1.0) p.tick();
  EXPECT_NEAR(p.t - t_release, kLimits.max_velocity / kLimits.acceleration, 1.5 * kDt);  // a / v_max per second
  EXPECT_LE(p.max_speed_step, kLimits.deceleration * kDt + 1e-9);
  p.playToEnd();
  EXPECT_NEAR(line.sample(p.tau).point.x(), 4.0, 1e-12);  // the same line, to its end
}

TEST(TimeScaling, AnOverrideOutsideOneToHundredPercentIsRefusedAndChangesNothing) {
  TimeScaling scaling(0.4);
  for (const double bad : {0.0, 0.005, 1.01, -0.5, std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity()}) {
    EXPECT_FALSE(scaling.setOverride(bad)) << bad;
    EXPECT_EQ(scaling.speedOverride(), 0.4);
  }
  EXPECT_TRUE(scaling.setOverride(0.01));
  EXPECT_TRUE(scaling.setOverride(1.0));
  EXPECT_EQ(TimeScaling(7.0).speedOverride(), 1.0);  // a bad start value falls back to full speed
}

TEST(TimeScaling, ARestartWhileBrakingStartsAtRest) {
  TimeScaling scaling(1.0);
  scaling.brake();
  scaling.restart();
  EXPECT_TRUE(scaling.atRest());
  EXPECT_EQ(scaling.advance(kDt, 0.0, 0.0, kLimits), 0.0);
  scaling.release();
  scaling.restart();
  EXPECT_EQ(scaling.rate(), 1.0);
}

}  // namespace
}  // namespace arm::time_scaling_test
