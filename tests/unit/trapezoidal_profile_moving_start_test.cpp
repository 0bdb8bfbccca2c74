// A profile that starts moving: the arm braking to a stop, pausing, or changing speed mid-move. It ends at rest
// on its distance, its velocity continuous from the start velocity, within its limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "arm_math/trapezoidal_profile.hpp"

namespace arm {
namespace {

ProfileLimits movingLimits(double v, double a, double d) {
  ProfileLimits l;
  l.max_velocity = v;
  l.acceleration = a;
  l.deceleration = d;
  return l;
}

// Continuity from v0, the bounds (the deceleration may be the profile's own, harder one), the end at rest.
void checkMovingStart(const TrapezoidalProfile& p, const ProfileLimits& l, double v0) {
  constexpr double dt = 1e-4;
  SCOPED_TRACE(::testing::Message() << "v0 " << v0 << " distance " << p.distance() << " duration " << p.duration_s());
  ProfileSample prev = p.sample(0.0);
  ASSERT_EQ(prev.position, 0.0);
  ASSERT_EQ(prev.velocity, v0);
  const double v_bound = std::max(l.max_velocity, v0);
  const double dec = std::max(l.deceleration, p.deceleration());
  const int n = static_cast<int>(std::ceil((p.duration_s() + 0.2) / dt));
  for (int k = 1; k <= n; ++k) {
    const double t = k * dt;
    const ProfileSample s = p.sample(t);
    ASSERT_LE(s.velocity, v_bound + 1e-12) << "t = " << t;
    ASSERT_GE(s.velocity, 0.0) << "t = " << t;
    ASSERT_LE(s.acceleration, l.acceleration + 1e-12) << "t = " << t;
    ASSERT_GE(s.acceleration, -dec - 1e-12) << "t = " << t;
    ASSERT_GE(s.position, prev.position) << "t = " << t;
    ASSERT_LE(s.position, p.distance()) << "t = " << t;
    ASSERT_LE(std::abs(s.velocity - prev.velocity), std::max(l.acceleration, dec) * dt + 1e-12) << "t = " << t;
    ASSERT_NEAR((s.position - prev.position) / dt, 0.5 * (s.velocity + prev.velocity), std::max(l.acceleration, dec) * dt)
        << "t = " << t;
    prev = s;
  }
  EXPECT_EQ(prev.position, p.distance());
  EXPECT_EQ(prev.velocity, 0.0);
}

TEST(TrapezoidalProfileMovingStart, FromRestItIsTheProfileItWas) {
  const ProfileLimits l = movingLimits(1.0, 0.5, 0.5);
  for (const double distance : {0.1, 0.7, 3.0}) {
    const TrapezoidalProfile from_rest(distance, l);
    const TrapezoidalProfile moving(distance, l, 0.0);
    for (double t = 0.0; t < from_rest.duration_s() + 0.1; t += 0.01) {
      EXPECT_EQ(moving.sample(t).position, from_rest.sample(t).position) << t;
      EXPECT_EQ(moving.sample(t).velocity, from_rest.sample(t).velocity) << t;
    }
  }
}

TEST(TrapezoidalProfileMovingStart, AStopFromCruiseTakesTheBrakingDistanceAtTheDeceleration) {
  const ProfileLimits l = movingLimits(1.0, 0.5, 0.4);
  const double v0 = 0.8;
  const double distance = TrapezoidalProfile::brakingDistance(v0, l);
  EXPECT_DOUBLE_EQ(distance, 0.8 * 0.8 / (2 * 0.4));  // 0.8 m
  const TrapezoidalProfile stop(distance, l, v0);
  EXPECT_NEAR(stop.duration_s(), v0 / 0.4, 1e-12);  // 2 s
  EXPECT_NEAR(stop.deceleration(), 0.4, 1e-12);
  EXPECT_NEAR(stop.sample(1.0).velocity, 0.4, 1e-12);
  EXPECT_NEAR(stop.sample(1.0).position, 0.8 * 1.0 - 0.5 * 0.4 * 1.0, 1e-12);
  checkMovingStart(stop, l, v0);
}

TEST(TrapezoidalProfileMovingStart, TooShortToStopItBrakesHarderAndNeverPassesTheEnd) {
  const ProfileLimits l = movingLimits(1.0, 0.5, 0.5);
  const TrapezoidalProfile p(0.25, l, 1.0);  // braking at 0.5 would take 1 m
  EXPECT_NEAR(p.deceleration(), 1.0 * 1.0 / (2 * 0.25), 1e-12);  // 2 m/s^2
  EXPECT_NEAR(p.duration_s(), 0.5, 1e-12);
  checkMovingStart(p, l, 1.0);
}

TEST(TrapezoidalProfileMovingStart, MovingOnItSpeedsUpToCruiseThenStops) {
  const ProfileLimits l = movingLimits(1.0, 0.5, 0.5);
  const TrapezoidalProfile p(3.0, l, 0.4);
  EXPECT_TRUE(p.reachesCruise());
  EXPECT_DOUBLE_EQ(p.peakVelocity(), 1.0);
  // (1 - 0.16) / 1 = 0.84 m up, 1 m down, 1.16 m of cruise.
  EXPECT_NEAR(p.duration_s(), 0.6 / 0.5 + 1.16 / 1.0 + 1.0 / 0.5, 1e-12);
  checkMovingStart(p, l, 0.4);
}

TEST(TrapezoidalProfileMovingStart, ASlowerSpeedLimitSlowsItDownFirst) {
  // A speed override lowered mid-move: the new limits are below the speed it has.
  const ProfileLimits l = movingLimits(0.25, 0.5, 0.5);
  const TrapezoidalProfile p(2.0, l, 1.0);
  EXPECT_DOUBLE_EQ(p.peakVelocity(), 0.25);
  EXPECT_NEAR(p.sample(0.75 / 0.5).velocity, 0.25, 1e-12);  // down to 0.25 m/s in 1.5 s
  EXPECT_LT(p.sample(0.1).acceleration, 0.0);
  checkMovingStart(p, l, 1.0);
}

TEST(TrapezoidalProfileMovingStart, ShortMovesFromEverySpeedEndAtRestOnTheDistance) {
  const ProfileLimits l = movingLimits(1.0, 0.7, 0.3);
  for (const double v0 : {0.05, 0.3, 0.9, 1.0, 1.4}) {
    for (const double distance : {0.01, 0.2, 0.5, 1.5, 4.0}) {
      checkMovingStart(TrapezoidalProfile(distance, l, v0), l, v0);
    }
  }
}

TEST(TrapezoidalProfileMovingStart, AnEndVelocityIsReachedExactlyOnTheDistance) {
  const ProfileLimits l = movingLimits(1.0, 0.5, 0.5);
  // From 0.2 m/s to 0.6 m/s over 1 m, too short to cruise: the peak is where speeding up and slowing down meet.
  const TrapezoidalProfile p(1.0, l, 0.2, 0.6);
  EXPECT_EQ(p.startVelocity(), 0.2);
  EXPECT_EQ(p.endVelocity(), 0.6);
  // (vp^2 - 0.04) / 1 + (vp^2 - 0.36) / 1 = 1: vp^2 = 0.7.
  EXPECT_NEAR(p.peakVelocity(), std::sqrt(0.7), 1e-12);
  const ProfileSample end = p.sample(p.duration_s());
  EXPECT_EQ(end.position, 1.0);
  EXPECT_EQ(end.velocity, 0.6);
  const double t = p.duration_s() - 1e-3;  // just before: still slowing down to it
  EXPECT_NEAR(p.sample(t).velocity, 0.6 + 0.5e-3, 1e-12);
  EXPECT_NEAR(p.sample(t).position, 1.0 - 0.6e-3 - 0.25e-6, 1e-12);
}

TEST(TrapezoidalProfileMovingStart, AnEndVelocityBeyondReachOrCruiseIsLowered) {
  const ProfileLimits l = movingLimits(1.0, 0.5, 0.5);
  // From rest over 0.04 m the acceleration reaches sqrt(2 a d) = 0.2 at most.
  const TrapezoidalProfile short_one(0.04, l, 0.0, 0.9);
  EXPECT_NEAR(short_one.endVelocity(), 0.2, 1e-12);
  EXPECT_NEAR(short_one.sample(short_one.duration_s()).position, 0.04, 1e-15);
  // Never above the cruise velocity.
  EXPECT_EQ(TrapezoidalProfile(10.0, l, 0.5, 3.0).endVelocity(), 1.0);
}

}  // namespace
}  // namespace arm
