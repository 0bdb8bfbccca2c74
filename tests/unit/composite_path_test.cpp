// Paths of several pieces: lines, an arc through a via point, and the blends that round their corners. Every blend
// stays within its radius of the corner point, and a point moving along the timed path keeps a continuous velocity
// through it; a corner without a blend is a stop.
#include "arm_math/composite_path.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace arm::composite_path_test {
namespace {

constexpr double kDt = 1e-3;
const ProfileLimits kLimits{1.0, 0.5, 0.5};

using V3 = Eigen::Vector3d;

// Plays the timed path tick by tick: the largest change of the velocity vector between ticks, and the slowest
// speed seen inside a time window.
struct Played {
  double max_velocity_step = 0.0;
  std::vector<PathSample> samples;
};
Played play(const CompositePath& path) {
  Played out;
  PathSample last = path.sample(0.0);
  for (double t = kDt; t <= path.duration_s() + kDt; t += kDt) {
    const PathSample now = path.sample(t);
    out.max_velocity_step = std::max(out.max_velocity_step, (now.velocity - last.velocity).norm());
    out.samples.push_back(now);
    last = now;
  }
  return out;
}

double distanceToPoint(const PathPiece& piece, const V3& point, int samples = 2000) {
  double best = INFINITY;
  for (int k = 0; k <= samples; ++k) best = std::min(best, (piece.point(piece.length() * k / samples) - point).norm());
  return best;
}

TEST(PathPiece, AnArcPassesThroughItsViaPointOnOneCircle) {
  const V3 from(0.3, 0.0, 0.0);
  const V3 to(0.0, 0.3, 1.0);
  const auto arc = PathPiece::arc(from, {0.3 * std::sqrt(0.5), 0.3 * std::sqrt(0.5)}, to);
  ASSERT_TRUE(arc.has_value());
  EXPECT_NEAR((arc->start() - from).norm(), 0.0, 1e-12);
  EXPECT_NEAR((arc->end() - to).norm(), 0.0, 1e-12);
  // A quarter circle of radius 0.3 about the origin, alpha rising by 1 rad: a helix of length hypot(0.15 pi, 1).
  EXPECT_NEAR(arc->length(), std::hypot(0.15 * M_PI, 1.0), 1e-12);
  for (int k = 0; k <= 100; ++k) EXPECT_NEAR(arc->point(arc->length() * k / 100).head<2>().norm(), 0.3, 1e-12);
  EXPECT_LT(distanceToPoint(*arc, V3(0.3 * std::sqrt(0.5), 0.3 * std::sqrt(0.5), 0.5)), 1e-3);
  // The same three points the other way round: clockwise.
  const auto back = PathPiece::arc(to, {0.3 * std::sqrt(0.5), 0.3 * std::sqrt(0.5)}, from);
  ASSERT_TRUE(back.has_value());
  EXPECT_NEAR(back->length(), arc->length(), 1e-12);
  EXPECT_NEAR((back->point(back->length() / 2) - arc->point(arc->length() / 2)).norm(), 0.0, 1e-12);
}

TEST(PathPiece, AnArcNeedsThreePointsNotOnOneLine) {
  EXPECT_FALSE(PathPiece::arc(V3(0, 0, 0), {0.1, 0.0}, V3(0.2, 0, 0)).has_value());
  EXPECT_FALSE(PathPiece::arc(V3(0, 0, 0), {0.0, 0.0}, V3(0.2, 0.1, 0)).has_value());
  EXPECT_FALSE(PathPiece::arc(V3(0.1, 0.1, 0), {0.2, 0.0}, V3(0.1, 0.1, 1)).has_value());
}

TEST(PathPiece, ABlendIsParametrisedByItsArcLength) {
  const PathPiece b = PathPiece::blend(V3(0, 0, 0), V3(1, 0, 0), V3(0.1, 0.1, 0), V3(0, 1, 0), 0.2 / 3.0);
  const int n = 1000;
  for (int k = 0; k < n; ++k) {
    const double s0 = b.length() * k / n, s1 = b.length() * (k + 1) / n;
    EXPECT_NEAR((b.point(s1) - b.point(s0)).norm(), s1 - s0, 1e-6 * (s1 - s0) + 1e-9) << k;
  }
  EXPECT_NEAR(b.tangent(0.0).dot(V3(1, 0, 0)), 1.0, 1e-12);
  EXPECT_NEAR(b.tangent(b.length()).dot(V3(0, 1, 0)), 1.0, 1e-12);
}

PieceRun runAt(double max_velocity, int move) {
  ProfileLimits limits = kLimits;
  limits.max_velocity = max_velocity;
  return {limits, 0, move, 0.0};
}

TEST(CompositePath, OneLineIsTimedAsTheTrapezoidalProfile) {
  CompositePath path;
  path.add(PathPiece::line(V3(0, 0, 0), V3(0.3, 0.1, 0.5)), runAt(1.0, 0));
  path.time();
  const TrapezoidalProfile profile(V3(0.3, 0.1, 0.5).norm(), kLimits);
  EXPECT_DOUBLE_EQ(path.duration_s(), profile.duration_s());
  for (const double t : {0.0, 0.3, 0.77, profile.duration_s()}) {
    EXPECT_NEAR(path.sample(t).point.norm(), profile.sample(t).position, 1e-12) << t;
  }
}

TEST(CompositePath, ACornerWithoutABlendIsAStop) {
  const PlannedPiece pieces[] = {{PathPiece::line(V3(0, 0, 0), V3(0.2, 0, 0)), runAt(1.0, 0), 0.0},
                                 {PathPiece::line(V3(0.2, 0, 0), V3(0.2, 0.2, 0)), runAt(1.0, 1), 0.0}};
  CompositePath path;
  ASSERT_TRUE(buildPath(pieces, 2, path));
  ASSERT_EQ(path.pieceCount(), 2);
  EXPECT_EQ(path.pieceProfile(0).endVelocity(), 0.0);
  EXPECT_EQ(path.sample(path.pieceStartTime(1)).velocity.norm(), 0.0);
  EXPECT_DOUBLE_EQ(path.duration_s(), 2.0 * TrapezoidalProfile(0.2, kLimits).duration_s());
}

// A zig-zag of five lines in (x, y, alpha) with blends, and a turn of 179 degrees among them.
std::vector<PlannedPiece> zigZag(double radius) {
  const std::vector<V3> corners = {V3(0.30, 0.00, 0.0), V3(0.30, 0.10, 0.2), V3(0.20, 0.15, 0.2),
                                   V3(0.25, 0.25, 0.6), V3(0.10, 0.25, 0.6), V3(0.30, 0.247, 0.6)};
  std::vector<PlannedPiece> pieces;
  for (size_t i = 0; i + 1 < corners.size(); ++i) {
    pieces.push_back({PathPiece::line(corners[i], corners[i + 1]), runAt(i == 2 ? 0.5 : 1.0, static_cast<int>(i)), radius});
  }
  pieces.back().blend_radius = 0.0;
  return pieces;
}

TEST(CompositePath, EveryBlendStaysWithinItsRadiusOfTheCorner) {
  const double radius = 0.02;
  const auto pieces = zigZag(radius);
  CompositePath path;
  ASSERT_TRUE(buildPath(pieces.data(), static_cast<int>(pieces.size()), path));
  int blends = 0;
  for (int i = 0; i < path.pieceCount(); ++i) {
    const PathPiece& p = path.piece(i);
    if (p.kind() != PathPiece::Kind::Blend) continue;
    ++blends;
    const V3 corner = pieces[static_cast<size_t>(path.run(i).move - 1)].piece.end();
    for (int k = 0; k <= 500; ++k) EXPECT_LE((p.point(p.length() * k / 500) - corner).norm(), radius + 1e-12);
    // It joins its neighbours without a kink.
    EXPECT_TRUE(path.flowsInto(i - 1));
    EXPECT_TRUE(path.flowsInto(i));
  }
  EXPECT_EQ(blends, 3 * 4) << "three corners, each blend in four parts; the 179-degree turn back is a stop";
  EXPECT_NEAR((path.goal() - pieces.back().piece.end()).norm(), 0.0, 1e-12);
}

TEST(CompositePath, TheVelocityIsContinuousThroughEveryBlendAndTheMotionDoesNotStop) {
  const auto pieces = zigZag(0.02);
  CompositePath path;
  ASSERT_TRUE(buildPath(pieces.data(), static_cast<int>(pieces.size()), path));
  const Played played = play(path);
  // Tangential and centripetal accelerations are each at most the limit: |dv| <= sqrt(2) a dt per tick.
  EXPECT_LE(played.max_velocity_step, std::sqrt(2.0) * kLimits.acceleration * kDt * 1.01);
  // Through a blend the speed stays above zero: the blends' pieces start and end moving.
  for (int i = 0; i < path.pieceCount(); ++i) {
    if (path.piece(i).kind() != PathPiece::Kind::Blend) continue;
    EXPECT_GT(path.pieceProfile(i).startVelocity(), 0.01) << i;
    EXPECT_GT(path.pieceProfile(i).endVelocity(), 0.01) << i;
  }
  // Blended, the whole runs faster than with a stop at every corner.
  auto stopping = zigZag(0.0);
  CompositePath stops;
  ASSERT_TRUE(buildPath(stopping.data(), static_cast<int>(stopping.size()), stops));
  EXPECT_LT(path.duration_s(), stops.duration_s() - 0.2);
  // And it ends where the last line ends, at rest.
  EXPECT_NEAR((path.sample(path.duration_s()).point - pieces.back().piece.end()).norm(), 0.0, 1e-12);
  EXPECT_EQ(path.sample(path.duration_s()).velocity.norm(), 0.0);
}

TEST(CompositePath, APieceSlowerThanItsNeighboursIsEnteredAtItsOwnSpeed) {
  const auto pieces = zigZag(0.02);
  CompositePath path;
  ASSERT_TRUE(buildPath(pieces.data(), static_cast<int>(pieces.size()), path));
  for (const PathSample& s : play(path).samples) {
    if (path.run(s.piece).move == 2) {
      EXPECT_LE(s.velocity.norm(), 0.5 + 1e-9);
    }
  }
}

TEST(CompositePath, ABlendBetweenALineAndAnArcStaysWithinItsRadius) {
  const auto arc = PathPiece::arc(V3(0.3, 0.1, 0.0), {0.25, 0.2}, V3(0.15, 0.25, 0.5));
  ASSERT_TRUE(arc.has_value());
  const PlannedPiece pieces[] = {{PathPiece::line(V3(0.35, -0.05, 0.0), V3(0.3, 0.1, 0.0)), runAt(1.0, 0), 0.03},
                                 {*arc, runAt(1.0, 1), 0.03},
                                 {PathPiece::line(V3(0.15, 0.25, 0.5), V3(0.0, 0.3, 0.5)), runAt(1.0, 2), 0.0}};
  CompositePath path;
  ASSERT_TRUE(buildPath(pieces, 3, path));
  int blends = 0;
  for (int i = 0; i < path.pieceCount(); ++i) {
    if (path.piece(i).kind() != PathPiece::Kind::Blend) continue;
    ++blends;
    const V3 corner = pieces[static_cast<size_t>(path.run(i).move - 1)].piece.end();
    for (int k = 0; k <= 200; ++k) EXPECT_LE((path.piece(i).point(path.piece(i).length() * k / 200) - corner).norm(), 0.03);
  }
  EXPECT_EQ(blends, 2 * 4);
  EXPECT_LE(play(path).max_velocity_step, std::sqrt(2.0) * kLimits.acceleration * kDt * 1.01);
}

TEST(CompositePath, ADwellHoldsAtRestAndAChangeOfSpaceStops) {
  PlannedPiece a{PathPiece::line(V3(0, 0, 0), V3(0.2, 0, 0)), runAt(1.0, 0), 0.05};
  PlannedPiece b{PathPiece::line(V3(0.2, 0, 0), V3(0.2, 0.2, 0)), runAt(1.0, 1), 0.05};
  a.run.dwell_after_s = 0.7;
  const PlannedPiece dwelling[] = {a, b};
  CompositePath path;
  ASSERT_TRUE(buildPath(dwelling, 2, path));
  ASSERT_EQ(path.pieceCount(), 2) << "no blend into a dwell";
  const double one = TrapezoidalProfile(0.2, kLimits).duration_s();
  EXPECT_NEAR(path.duration_s(), 2 * one + 0.7, 1e-12);
  EXPECT_EQ(path.sample(one + 0.35).velocity.norm(), 0.0);
  EXPECT_NEAR((path.sample(one + 0.35).point - V3(0.2, 0, 0)).norm(), 0.0, 1e-12);

  a.run.dwell_after_s = 0.0;
  b.run.tag = 1;  // another space: no blend either
  const PlannedPiece switching[] = {a, b};
  ASSERT_TRUE(buildPath(switching, 2, path));
  EXPECT_EQ(path.pieceCount(), 2);
  EXPECT_EQ(path.pieceProfile(0).endVelocity(), 0.0);
}

}  // namespace
}  // namespace arm::composite_path_test
