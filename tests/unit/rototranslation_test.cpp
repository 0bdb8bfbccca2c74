// The lecture's 2D roto-translation in homogeneous coordinates (DESIGN.md "The model"):
//   [x y 1]' = [[c -s X0] [s c Y0] [0 0 1]] [x' y' 1]'
#include "arm_math/rototranslation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "arm_math/angles.hpp"

namespace arm {
namespace {

constexpr double kFrameTol = 1e-15;

TEST(Rototranslation, DefaultIsIdentity) {
  const Rototranslation2d t;
  EXPECT_TRUE(t.matrix().isIdentity(0.0));
  EXPECT_EQ(t.apply({0.3, -0.7}), Eigen::Vector2d(0.3, -0.7));
  EXPECT_EQ(t.origin(), Eigen::Vector2d(0.0, 0.0));
  EXPECT_EQ(t.angle(), 0.0);
}

TEST(Rototranslation, MatrixLayoutIsExactlyTheLectures) {
  // theta = pi/6: c = sqrt(3)/2, s = 1/2; X0 = 1.5, Y0 = -2.
  const auto t = Rototranslation2d::make(kPi / 6.0, 1.5, -2.0);
  const Eigen::Matrix3d& m = t.matrix();
  const double c = std::sqrt(3.0) / 2.0;
  const double s = 0.5;
  EXPECT_NEAR(m(0, 0), c, kFrameTol);
  EXPECT_NEAR(m(0, 1), -s, kFrameTol);  // the minus sits in the first row
  EXPECT_EQ(m(0, 2), 1.5);
  EXPECT_NEAR(m(1, 0), s, kFrameTol);
  EXPECT_NEAR(m(1, 1), c, kFrameTol);
  EXPECT_EQ(m(1, 2), -2.0);
  EXPECT_EQ(m(2, 0), 0.0);
  EXPECT_EQ(m(2, 1), 0.0);
  EXPECT_EQ(m(2, 2), 1.0);
}

TEST(Rototranslation, OriginAndAngle) {
  const auto t = Rototranslation2d::make(2.5, 0.25, -0.125);
  EXPECT_EQ(t.origin(), Eigen::Vector2d(0.25, -0.125));
  EXPECT_NEAR(t.angle(), 2.5, kFrameTol);
  EXPECT_NEAR(Rototranslation2d::make(-3.0, 0.0, 0.0).angle(), -3.0, kFrameTol);
  // The angle is reported in (-pi, pi]: 4 rad comes back as 4 - 2 pi.
  EXPECT_NEAR(Rototranslation2d::make(4.0, 0.0, 0.0).angle(), 4.0 - 2.0 * kPi, 1e-14);
}

TEST(Rototranslation, ApplyToPointsHandWorked) {
  // Rotate by +90 deg, then translate by (1, 2).
  const auto t = Rototranslation2d::make(kPi / 2.0, 1.0, 2.0);
  // (1, 0) -> rotated (0, 1) -> (1, 3).
  const Eigen::Vector2d a = t.apply({1.0, 0.0});
  EXPECT_NEAR(a.x(), 1.0, kFrameTol);
  EXPECT_NEAR(a.y(), 3.0, kFrameTol);
  // (0, 1) -> rotated (-1, 0) -> (0, 2).
  const Eigen::Vector2d b = t.apply({0.0, 1.0});
  EXPECT_NEAR(b.x(), 0.0, kFrameTol);
  EXPECT_NEAR(b.y(), 2.0, kFrameTol);
  // The frame's own origin lands on (X0, Y0).
  EXPECT_EQ(t.apply({0.0, 0.0}), Eigen::Vector2d(1.0, 2.0));

  // theta = pi/6, (X0, Y0) = (0.1, 0.2), point (0.2, 0.1):
  //   x = 0.1 + c*0.2 - s*0.1 = 0.1 + 0.17320508075688773 - 0.05 = 0.22320508075688773
  //   y = 0.2 + s*0.2 + c*0.1 = 0.2 + 0.1 + 0.08660254037844387 = 0.38660254037844387
  const Eigen::Vector2d p = Rototranslation2d::make(kPi / 6.0, 0.1, 0.2).apply({0.2, 0.1});
  EXPECT_NEAR(p.x(), 0.22320508075688773, kFrameTol);
  EXPECT_NEAR(p.y(), 0.38660254037844387, kFrameTol);
}

TEST(Rototranslation, CompositionHandWorked) {
  // Parent: rotate +90 deg about (1, 0). Child: translate 0.2 along x', no rotation.
  const auto parent = Rototranslation2d::make(kPi / 2.0, 1.0, 0.0);
  const auto child = Rototranslation2d::make(0.0, 0.2, 0.0);
  const auto pc = parent * child;
  // The child's origin, (0.2, 0) in the parent frame, becomes (1, 0.2) in the base frame.
  EXPECT_NEAR(pc.origin().x(), 1.0, kFrameTol);
  EXPECT_NEAR(pc.origin().y(), 0.2, kFrameTol);
  EXPECT_NEAR(pc.angle(), kPi / 2.0, kFrameTol);
  // The other order is a different transform: translate first in the base frame, then rotate.
  const auto cp = child * parent;
  EXPECT_NEAR(cp.origin().x(), 1.2, kFrameTol);
  EXPECT_NEAR(cp.origin().y(), 0.0, kFrameTol);

  // Angles add under composition, translations go through the parent's rotation.
  const auto a = Rototranslation2d::make(0.3, 0.1, -0.2);
  const auto b = Rototranslation2d::make(0.5, 0.4, 0.0);
  const auto ab = a * b;
  EXPECT_NEAR(ab.angle(), 0.8, kFrameTol);
  EXPECT_NEAR(ab.origin().x(), 0.1 + 0.4 * std::cos(0.3), kFrameTol);
  EXPECT_NEAR(ab.origin().y(), -0.2 + 0.4 * std::sin(0.3), kFrameTol);
  EXPECT_EQ(ab.matrix()(2, 0), 0.0);
  EXPECT_EQ(ab.matrix()(2, 1), 0.0);
  EXPECT_EQ(ab.matrix()(2, 2), 1.0);
  // And the whole matrix is make(0.8, origin).
  EXPECT_TRUE(ab.matrix().isApprox(
      Rototranslation2d::make(0.8, ab.origin().x(), ab.origin().y()).matrix(), 1e-15));
}

TEST(Rototranslation, ComposedApplyEqualsApplyingInTurn) {
  std::mt19937 rng(20261212);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::uniform_real_distribution<double> offset(-1.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const auto a = Rototranslation2d::make(angle(rng), offset(rng), offset(rng));
    const auto b = Rototranslation2d::make(angle(rng), offset(rng), offset(rng));
    const Eigen::Vector2d p(offset(rng), offset(rng));
    const Eigen::Vector2d composed = (a * b).apply(p);
    const Eigen::Vector2d in_turn = a.apply(b.apply(p));
    ASSERT_NEAR(composed.x(), in_turn.x(), 1e-14) << "sample " << i;
    ASSERT_NEAR(composed.y(), in_turn.y(), 1e-14) << "sample " << i;
    // A rigid transform keeps distances.
    const Eigen::Vector2d q(offset(rng), offset(rng));
    ASSERT_NEAR((a.apply(p) - a.apply(q)).norm(), (p - q).norm(), 1e-14) << "sample " << i;
  }
}

}  // namespace
}  // namespace arm
