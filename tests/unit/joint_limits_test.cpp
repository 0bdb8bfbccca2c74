// Joint-position limits: containment, the first violation, and fitting angles in by whole turns.
#include "arm_math/joint_limits.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <limits>

#include "arm_math/angles.hpp"

namespace arm {
namespace {

const double kNaNLimit = std::numeric_limits<double>::quiet_NaN();
const double kInfLimit = std::numeric_limits<double>::infinity();

JointLimits limits(double lo, double hi) {
  JointLimits l;
  l.min_rad = JointVector::Constant(lo);
  l.max_rad = JointVector::Constant(hi);
  return l;
}

TEST(JointLimits, DefaultIsPlusMinusPi) {
  const JointLimits l;
  EXPECT_EQ(l.min_rad, JointVector::Constant(-kPi));
  EXPECT_EQ(l.max_rad, JointVector::Constant(kPi));
}

TEST(JointLimits, ContainsAndFirstViolation) {
  const JointLimits l;
  EXPECT_TRUE(l.contains({0.0, 0.0, 0.0}));
  EXPECT_FALSE(l.firstViolation({0.0, 0.0, 0.0}).has_value());
  // The limits themselves are inside.
  EXPECT_TRUE(l.contains({kPi, -kPi, 3.0}));
  // Outside, by joint.
  EXPECT_EQ(l.firstViolation({3.2, 0.0, 0.0}), 0);
  EXPECT_EQ(l.firstViolation({0.0, -3.2, 0.0}), 1);
  EXPECT_EQ(l.firstViolation({0.0, 0.0, -3.5}), 2);
  EXPECT_FALSE(l.contains({0.0, 0.0, -3.5}));
  // The first one when several are out.
  EXPECT_EQ(l.firstViolation({0.0, 4.0, 5.0}), 1);
  EXPECT_EQ(l.firstViolation({-4.0, 4.0, 5.0}), 0);
  // Just past a limit by one ulp is outside.
  EXPECT_EQ(l.firstViolation({std::nextafter(kPi, 4.0), 0.0, 0.0}), 0);
}

TEST(JointLimits, NaNAndInfAreViolations) {
  const JointLimits l;
  EXPECT_EQ(l.firstViolation({kNaNLimit, 0.0, 0.0}), 0);
  EXPECT_EQ(l.firstViolation({0.0, kNaNLimit, 0.0}), 1);
  EXPECT_EQ(l.firstViolation({0.0, 0.0, kNaNLimit}), 2);
  EXPECT_FALSE(l.contains({0.0, kNaNLimit, 0.0}));
  EXPECT_EQ(l.firstViolation({0.0, kInfLimit, 0.0}), 1);
  EXPECT_EQ(l.firstViolation({0.0, 0.0, -kInfLimit}), 2);
  // Even with infinite limits, NaN is not inside.
  const JointLimits open = limits(-kInfLimit, kInfLimit);
  EXPECT_TRUE(open.contains({1e300, -1e300, 0.0}));
  EXPECT_EQ(open.firstViolation({0.0, 0.0, kNaNLimit}), 2);
}

TEST(JointLimits, PerJointLimits) {
  JointLimits l;
  l.min_rad = {-1.0, 0.0, -0.5};
  l.max_rad = {1.0, 2.0, 0.5};
  EXPECT_TRUE(l.contains({-1.0, 2.0, 0.0}));
  EXPECT_EQ(l.firstViolation({0.0, -0.01, 0.0}), 1);
  EXPECT_EQ(l.firstViolation({0.0, 1.0, 0.6}), 2);
}

TEST(JointLimits, FitIntoLimitsByWholeTurns) {
  const JointLimits l;  // +-pi
  const auto fitted = l.fitIntoLimits({4.0, -4.0, 7.0}, JointVector::Zero());
  ASSERT_TRUE(fitted.has_value());
  EXPECT_NEAR((*fitted)[0], 4.0 - kTwoPi, 1e-15);
  EXPECT_NEAR((*fitted)[1], -4.0 + kTwoPi, 1e-15);
  EXPECT_NEAR((*fitted)[2], 7.0 - kTwoPi, 1e-15);
  EXPECT_TRUE(l.contains(*fitted));
  // Already inside: unchanged.
  const auto same = l.fitIntoLimits({0.1, -0.2, 3.0}, JointVector::Zero());
  ASSERT_TRUE(same.has_value());
  EXPECT_EQ(*same, JointVector(0.1, -0.2, 3.0));
  // Several turns away.
  const auto far = l.fitIntoLimits({0.5 + 3 * kTwoPi, 0.5 - 5 * kTwoPi, 0.0}, JointVector::Zero());
  ASSERT_TRUE(far.has_value());
  EXPECT_NEAR((*far)[0], 0.5, 1e-13);
  EXPECT_NEAR((*far)[1], 0.5, 1e-13);
}

TEST(JointLimits, FitIntoLimitsChoosesTheTurnNearestToNear) {
  // Limits [-4, 8] hold two representations of 1.0: 1.0 and 1.0 + 2 pi = 7.283 (1.0 - 2 pi = -5.28 is out).
  const JointLimits l = limits(-4.0, 8.0);
  auto pick = [&](double near) { return (*l.fitIntoLimits({1.0, 0.0, 0.0}, {near, 0.0, 0.0}))[0]; };
  EXPECT_NEAR(pick(6.0), 1.0 + kTwoPi, 1e-15);  // |7.283 - 6| = 1.28 < |1 - 6| = 5
  EXPECT_NEAR(pick(3.0), 1.0, 1e-15);           // |1 - 3| = 2 < |7.283 - 3| = 4.28
  EXPECT_NEAR(pick(-3.0), 1.0, 1e-15);          // the only candidate on that side
  EXPECT_NEAR(pick(100.0), 1.0 + kTwoPi, 1e-15);
  // The same when the input is given on the other turn.
  EXPECT_NEAR((*l.fitIntoLimits({1.0 + kTwoPi, 0.0, 0.0}, {0.0, 0.0, 0.0}))[0], 1.0, 1e-15);

  // With +-2 pi limits: 1.0 or 1.0 - 2 pi.
  const JointLimits wide = limits(-kTwoPi, kTwoPi);
  EXPECT_NEAR((*wide.fitIntoLimits({1.0, 1.0, 1.0}, {-5.0, 5.0, 0.0}))[0], 1.0 - kTwoPi, 1e-15);
  EXPECT_NEAR((*wide.fitIntoLimits({1.0, 1.0, 1.0}, {-5.0, 5.0, 0.0}))[1], 1.0, 1e-15);
}

TEST(JointLimits, FitIntoLimitsAtThePiEdge) {
  // 3 pi is both pi and -pi: the one nearer `near` wins.
  const JointLimits l;
  const auto plus = l.fitIntoLimits({3 * kPi, 0.0, 0.0}, {0.5, 0.0, 0.0});
  const auto minus = l.fitIntoLimits({3 * kPi, 0.0, 0.0}, {-0.5, 0.0, 0.0});
  ASSERT_TRUE(plus.has_value());
  ASSERT_TRUE(minus.has_value());
  EXPECT_NEAR((*plus)[0], kPi, 1e-12);
  EXPECT_NEAR((*minus)[0], -kPi, 1e-12);
  EXPECT_TRUE(l.contains(*plus));
  EXPECT_TRUE(l.contains(*minus));
  // A hair past pi: with near = 3 it is clamped onto pi, with near = -3 it becomes -pi + 1e-13.
  const auto hair_plus = l.fitIntoLimits({kPi + 1e-13, 0.0, 0.0}, {3.0, 0.0, 0.0});
  const auto hair_minus = l.fitIntoLimits({kPi + 1e-13, 0.0, 0.0}, {-3.0, 0.0, 0.0});
  ASSERT_TRUE(hair_plus.has_value());
  ASSERT_TRUE(hair_minus.has_value());
  EXPECT_EQ((*hair_plus)[0], kPi);
  EXPECT_NEAR((*hair_minus)[0], -kPi + 1e-13, 1e-15);
  EXPECT_TRUE(l.contains(*hair_plus));
  EXPECT_TRUE(l.contains(*hair_minus));
}

TEST(JointLimits, FitIntoLimitsToleratesRoundingAtAOneSidedLimit) {
  // Limits [0, pi]: pi + 1e-13 has no whole-turn image inside, but it is pi up to rounding: clamped onto pi.
  // Likewise -1e-13 onto 0. A real excursion (1e-6) is not accepted.
  JointLimits l;
  l.min_rad = JointVector::Constant(0.0);
  l.max_rad = JointVector::Constant(kPi);
  const auto fitted = l.fitIntoLimits({kPi + 1e-13, -1e-13, 1.0}, JointVector::Zero());
  ASSERT_TRUE(fitted.has_value());
  EXPECT_EQ((*fitted)[0], kPi);
  EXPECT_EQ((*fitted)[1], 0.0);
  EXPECT_EQ((*fitted)[2], 1.0);
  EXPECT_TRUE(l.contains(*fitted));
  EXPECT_FALSE(l.fitIntoLimits({kPi + 1e-6, 0.0, 0.0}, JointVector::Zero()).has_value());
  EXPECT_FALSE(l.fitIntoLimits({0.0, -1e-6, 0.0}, JointVector::Zero()).has_value());
}

TEST(JointLimits, FitIntoLimitsImpossible) {
  // [0.1, 0.2] holds no 1.0 + 2 pi k.
  JointLimits l;
  l.min_rad = {0.1, -kPi, -kPi};
  l.max_rad = {0.2, kPi, kPi};
  EXPECT_FALSE(l.fitIntoLimits({1.0, 0.0, 0.0}, JointVector::Zero()).has_value());
  // But 0.15 + 2 pi fits there.
  const auto ok = l.fitIntoLimits({0.15 + kTwoPi, 0.0, 0.0}, JointVector::Zero());
  ASSERT_TRUE(ok.has_value());
  EXPECT_NEAR((*ok)[0], 0.15, 1e-15);
  // Only one joint impossible is enough.
  JointLimits j3;
  j3.min_rad = {-kPi, -kPi, 0.1};
  j3.max_rad = {kPi, kPi, 0.2};
  EXPECT_FALSE(j3.fitIntoLimits({0.0, 0.0, 1.0}, JointVector::Zero()).has_value());
}

TEST(JointLimits, FitIntoLimitsRejectsNaN) {
  const JointLimits l;
  EXPECT_FALSE(l.fitIntoLimits({kNaNLimit, 0.0, 0.0}, JointVector::Zero()).has_value());
  EXPECT_FALSE(l.fitIntoLimits({0.0, 0.0, kNaNLimit}, JointVector::Zero()).has_value());
}

// Infinite or absurdly large angles must give an answer (nothing, or an angle inside the limits) and
// return: the controller calls this every tick. Run in a child process with an alarm, so that a
// non-terminating loop fails this test instead of hanging the whole suite.
void fitMustReturn(double angle) {
  alarm(2);  // SIGALRM kills the child if the call does not return
  const JointLimits l;
  const auto fitted = l.fitIntoLimits({angle, 0.0, 0.0}, JointVector::Zero());
  std::exit(!fitted.has_value() || l.contains(*fitted) ? 0 : 1);
}

TEST(JointLimitsDeathTest, FitIntoLimitsReturnsForInfiniteAngles) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(fitMustReturn(kInfLimit), ::testing::ExitedWithCode(0), "") << "fitIntoLimits(+Inf) did not return";
  EXPECT_EXIT(fitMustReturn(-kInfLimit), ::testing::ExitedWithCode(0), "") << "fitIntoLimits(-Inf) did not return";
}

TEST(JointLimitsDeathTest, FitIntoLimitsReturnsForHugeAngles) {
  // Beyond 2^53 * 2 pi = 5.7e16 rad the turn count k no longer changes under k += 1.
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(fitMustReturn(1e17), ::testing::ExitedWithCode(0), "") << "fitIntoLimits(1e17) did not return";
  EXPECT_EXIT(fitMustReturn(-1e300), ::testing::ExitedWithCode(0), "") << "fitIntoLimits(-1e300) did not return";
}

}  // namespace
}  // namespace arm
