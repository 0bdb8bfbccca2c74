// Trapezoidal velocity profile: accelerate, cruise, decelerate; a triangle when the move is too short.
#include "arm_math/trapezoidal_profile.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace arm {
namespace {

constexpr double kProfileTol = 1e-12;

ProfileLimits limits(double v, double a, double d) {
  ProfileLimits l;
  l.max_velocity = v;
  l.acceleration = a;
  l.deceleration = d;
  return l;
}

// Samples the whole profile at a fine step and checks every bound by finite differences.
void checkProfileBounds(const TrapezoidalProfile& p, const ProfileLimits& l) {
  constexpr double dt = 1e-4;
  const double a_max = std::max(l.acceleration, l.deceleration);
  const int n = static_cast<int>(std::ceil((p.duration_s() + 0.5) / dt));
  SCOPED_TRACE(::testing::Message() << "duration " << p.duration_s() << " distance " << p.distance());
  ProfileSample prev = p.sample(0.0);
  EXPECT_EQ(prev.position, 0.0);
  EXPECT_EQ(prev.velocity, 0.0);
  double prev_fd_velocity = 0.0;
  for (int k = 1; k <= n; ++k) {
    const double t = k * dt;
    const ProfileSample s = p.sample(t);
    // The sample's own velocity and acceleration respect the limits.
    ASSERT_LE(s.velocity, l.max_velocity + 1e-12) << "t = " << t;
    ASSERT_GE(s.velocity, 0.0) << "t = " << t;
    ASSERT_LE(s.acceleration, l.acceleration + 1e-12) << "t = " << t;
    ASSERT_GE(s.acceleration, -l.deceleration - 1e-12) << "t = " << t;
    // Position is monotonic, continuous, within [0, distance].
    ASSERT_GE(s.position, prev.position) << "t = " << t;
    ASSERT_LE(s.position, p.distance()) << "t = " << t;
    ASSERT_GE(s.position, 0.0) << "t = " << t;
    const double fd_velocity = (s.position - prev.position) / dt;
    ASSERT_LE(fd_velocity, l.max_velocity + 1e-9) << "t = " << t;
    // Velocity is continuous: it changes by at most a dt per step, and so does the finite difference.
    ASSERT_LE(std::abs(s.velocity - prev.velocity), a_max * dt + 1e-12) << "t = " << t;
    const double fd_acc = (s.velocity - prev.velocity) / dt;
    ASSERT_LE(fd_acc, l.acceleration + 1e-6) << "t = " << t;
    ASSERT_GE(fd_acc, -l.deceleration - 1e-6) << "t = " << t;
    // Second difference of the position: the acceleration bound holds on positions too.
    if (k >= 2) {
      const double fd2 = (fd_velocity - prev_fd_velocity) / dt;
      ASSERT_LE(fd2, l.acceleration + 1e-4) << "t = " << t;
      ASSERT_GE(fd2, -l.deceleration - 1e-4) << "t = " << t;
    }
    // The sampled velocity agrees with the slope of the position.
    ASSERT_NEAR(fd_velocity, 0.5 * (s.velocity + prev.velocity), a_max * dt) << "t = " << t;
    prev_fd_velocity = fd_velocity;
    prev = s;
  }
  // Stopped at the end, exactly on the distance.
  EXPECT_EQ(prev.position, p.distance());
  EXPECT_EQ(prev.velocity, 0.0);
}

TEST(TrapezoidalProfile, LongMoveCruises) {
  // Defaults v = 1, a = d = 0.5, D = 5: each ramp takes v / a = 2 s and covers v^2 / (2a) = 1.
  //   duration = D / v + v / (2a) + v / (2d) = 5 + 1 + 1 = 7 s; cruise 3 s.
  const ProfileLimits l;
  EXPECT_EQ(l.max_velocity, 1.0);
  EXPECT_EQ(l.acceleration, 0.5);
  EXPECT_EQ(l.deceleration, 0.5);
  const TrapezoidalProfile p(5.0, l);
  EXPECT_TRUE(p.reachesCruise());
  EXPECT_EQ(p.distance(), 5.0);
  EXPECT_EQ(p.peakVelocity(), 1.0);
  EXPECT_NEAR(p.duration_s(), 5.0 / 1.0 + 1.0 / (2 * 0.5) + 1.0 / (2 * 0.5), kProfileTol);
  // Hand-worked samples.
  const ProfileSample s1 = p.sample(1.0);  // accelerating: 0.5 a t^2 = 0.25, v = a t = 0.5
  EXPECT_NEAR(s1.position, 0.25, kProfileTol);
  EXPECT_NEAR(s1.velocity, 0.5, kProfileTol);
  EXPECT_EQ(s1.acceleration, 0.5);
  const ProfileSample s2 = p.sample(3.5);  // cruising: 1 + 1.5 = 2.5, the midpoint
  EXPECT_NEAR(s2.position, 2.5, kProfileTol);
  EXPECT_EQ(s2.velocity, 1.0);
  EXPECT_EQ(s2.acceleration, 0.0);
  const ProfileSample s3 = p.sample(6.0);  // decelerating, 1 s left: 5 - 0.5 d 1^2 = 4.75, v = 0.5
  EXPECT_NEAR(s3.position, 4.75, kProfileTol);
  EXPECT_NEAR(s3.velocity, 0.5, kProfileTol);
  EXPECT_EQ(s3.acceleration, -0.5);
  // Exactly on the distance at the duration and after it.
  EXPECT_EQ(p.sample(p.duration_s()).position, 5.0);
  EXPECT_EQ(p.sample(p.duration_s()).velocity, 0.0);
  EXPECT_EQ(p.sample(100.0).position, 5.0);
  EXPECT_EQ(p.sample(100.0).velocity, 0.0);
  EXPECT_EQ(p.sample(-1.0).position, 0.0);
  checkProfileBounds(p, l);
}

TEST(TrapezoidalProfile, AsymmetricLongMove) {
  // v = 1, a = 2, d = 0.5, D = 3: ramps 0.25 + 1 = 1.25 <= 3, so it cruises.
  //   duration = 3 + 1 / 4 + 1 / 1 = 4.25 s; acceleration over at 0.5 s, deceleration from 2.25 s.
  const ProfileLimits l = limits(1.0, 2.0, 0.5);
  const TrapezoidalProfile p(3.0, l);
  EXPECT_TRUE(p.reachesCruise());
  EXPECT_NEAR(p.duration_s(), 4.25, kProfileTol);
  EXPECT_NEAR(p.sample(0.25).position, 0.5 * 2.0 * 0.25 * 0.25, kProfileTol);
  EXPECT_NEAR(p.sample(0.5).velocity, 1.0, kProfileTol);
  EXPECT_NEAR(p.sample(2.25).velocity, 1.0, kProfileTol);
  EXPECT_NEAR(p.sample(3.25).velocity, 0.5, kProfileTol);  // 1 s left at d = 0.5
  EXPECT_EQ(p.sample(3.25).acceleration, -0.5);
  checkProfileBounds(p, l);
}

TEST(TrapezoidalProfile, ShortMoveIsATriangle) {
  // Defaults, D = 0.5 < 2 (both ramps): peak = sqrt(2 D a d / (a + d)) = sqrt(2 * 0.5 * 0.25 / 1) = 0.5 < 1.
  //   t_acc = t_dec = 0.5 / 0.5 = 1 s, duration 2 s.
  const ProfileLimits l;
  const TrapezoidalProfile p(0.5, l);
  EXPECT_FALSE(p.reachesCruise());
  EXPECT_NEAR(p.peakVelocity(), 0.5, kProfileTol);
  EXPECT_LT(p.peakVelocity(), l.max_velocity);
  EXPECT_NEAR(p.duration_s(), 2.0, kProfileTol);
  EXPECT_NEAR(p.sample(1.0).velocity, 0.5, kProfileTol);
  EXPECT_NEAR(p.sample(1.0).position, 0.25, kProfileTol);
  EXPECT_EQ(p.sample(p.duration_s()).position, 0.5);
  checkProfileBounds(p, l);
}

TEST(TrapezoidalProfile, AsymmetricTriangle) {
  // v = 10 (never reached), a = 2, d = 0.5, D = 1:
  //   peak = sqrt(2 * 1 * 2 * 0.5 / 2.5) = sqrt(0.8) = 0.894427...
  //   duration = peak / a + peak / d = sqrt(0.8) * 2.5 = sqrt(5) = 2.236068...
  const ProfileLimits l = limits(10.0, 2.0, 0.5);
  const TrapezoidalProfile p(1.0, l);
  EXPECT_FALSE(p.reachesCruise());
  EXPECT_NEAR(p.peakVelocity(), std::sqrt(0.8), kProfileTol);
  EXPECT_NEAR(p.duration_s(), std::sqrt(5.0), kProfileTol);
  // At the peak, t = peak / a: covered 0.5 a t^2 = peak^2 / (2a) = 0.2 of the 1.
  const double t_peak = std::sqrt(0.8) / 2.0;
  EXPECT_NEAR(p.sample(t_peak).position, 0.2, 1e-9);
  EXPECT_NEAR(p.sample(t_peak).velocity, std::sqrt(0.8), 1e-9);
  checkProfileBounds(p, l);
}

TEST(TrapezoidalProfile, ExactlyRampLengthPeaksAtMaxVelocity) {
  // D = 2 with the defaults: both ramps and no cruise; peak is exactly v_max, duration 4 s.
  const TrapezoidalProfile p(2.0, ProfileLimits{});
  EXPECT_NEAR(p.peakVelocity(), 1.0, kProfileTol);
  EXPECT_NEAR(p.duration_s(), 4.0, kProfileTol);
  checkProfileBounds(p, ProfileLimits{});
}

TEST(TrapezoidalProfile, ManyDistancesAndLimits) {
  for (const double distance : {1e-6, 0.01, 0.3, 1.0, 2.5, 10.0}) {
    for (const ProfileLimits& l : {limits(1.0, 0.5, 0.5), limits(0.2, 3.0, 1.0), limits(2.0, 0.5, 4.0)}) {
      SCOPED_TRACE(::testing::Message() << "D " << distance << " v " << l.max_velocity << " a " << l.acceleration
                                        << " d " << l.deceleration);
      const TrapezoidalProfile p(distance, l);
      const double v = l.max_velocity;
      const double a = l.acceleration;
      const double d = l.deceleration;
      if (p.reachesCruise()) {
        EXPECT_EQ(p.peakVelocity(), v);
        EXPECT_NEAR(p.duration_s(), distance / v + v / (2 * a) + v / (2 * d), 1e-12);
      } else {
        const double peak = std::sqrt(2 * distance * a * d / (a + d));
        EXPECT_LE(peak, v + 1e-12);
        EXPECT_NEAR(p.peakVelocity(), peak, 1e-12);
        EXPECT_NEAR(p.duration_s(), peak / a + peak / d, 1e-12);
      }
      EXPECT_EQ(p.sample(p.duration_s()).position, distance);
      if (distance <= 2.5) checkProfileBounds(p, l);  // keep the sample count small
      if (HasFailure()) return;
    }
  }
}

TEST(TrapezoidalProfile, ZeroDistanceIsEmpty) {
  const TrapezoidalProfile p(0.0, ProfileLimits{});
  EXPECT_EQ(p.duration_s(), 0.0);
  EXPECT_EQ(p.distance(), 0.0);
  EXPECT_FALSE(p.reachesCruise());
  for (const double t : {-1.0, 0.0, 0.5, 10.0}) {
    const ProfileSample s = p.sample(t);
    EXPECT_EQ(s.position, 0.0);
    EXPECT_EQ(s.velocity, 0.0);
    EXPECT_EQ(s.acceleration, 0.0);
  }
  // A negative distance is empty too, and so is a default-constructed profile.
  EXPECT_EQ(TrapezoidalProfile(-3.0, ProfileLimits{}).duration_s(), 0.0);
  EXPECT_EQ(TrapezoidalProfile(-3.0, ProfileLimits{}).sample(1.0).position, 0.0);
  EXPECT_EQ(TrapezoidalProfile{}.duration_s(), 0.0);
}

}  // namespace
}  // namespace arm
