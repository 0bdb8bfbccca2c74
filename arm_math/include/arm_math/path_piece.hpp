#pragma once
// One piece of a path in a 3-space ((x, y, alpha) or joint space), parametrised by its arc length s in
// [0, length]: a straight line, a circular arc, or the smooth curve that blends a corner between two pieces.
#include <Eigen/Core>

#include <array>
#include <optional>

namespace arm {

class PathPiece {
 public:
  enum class Kind { Line, Arc, Blend };

  PathPiece() = default;  // a line of zero length at the origin

  static PathPiece line(const Eigen::Vector3d& from, const Eigen::Vector3d& to);
  // The circle in the first two coordinates through from, via and to, from `from` to `to` the way that passes
  // `via`; the third coordinate (alpha) goes linearly along it. Nothing when the three points are (nearly) on one
  // line or two of them coincide (from and to included): there is no such circle.
  static std::optional<PathPiece> arc(const Eigen::Vector3d& from, const Eigen::Vector2d& via, const Eigen::Vector3d& to);
  // A cubic Bezier from p0, leaving along the unit vector t0, to p3, arriving along the unit vector t3, its inner
  // control points `reach` along them: it joins both pieces with the same direction, so a point moving along the
  // path keeps a continuous velocity. For two lines meeting at a corner c, with p0 and p3 at distance r from c and
  // reach = 2r/3, it is the parabola with control point c, inside the triangle (p0, c, p3).
  static PathPiece blend(const Eigen::Vector3d& p0, const Eigen::Vector3d& t0, const Eigen::Vector3d& p3,
                         const Eigen::Vector3d& t3, double reach);

  // The part from s0 to s1 (0 <= s0 < s1 <= length), as a piece of its own.
  PathPiece trimmed(double s0, double s1) const;

  Kind kind() const { return kind_; }
  double length() const { return length_; }
  Eigen::Vector3d point(double s) const;
  Eigen::Vector3d tangent(double s) const;  // unit, d point / ds; zero for a piece of zero length
  Eigen::Vector3d start() const { return point(0.0); }
  Eigen::Vector3d end() const { return point(length_); }
  double maxCurvature() const { return max_curvature_; }  // 1/m (or 1/rad): 0 for a line

 private:
  static constexpr int kTable = 64;  // a blend's arc length is tabulated at this many intervals of its parameter

  Eigen::Vector3d bezier(double u) const;
  Eigen::Vector3d bezierDerivative(double u) const;
  double bezierParameter(double s) const;  // u at arc length s from the curve's start, C1 in s

  Kind kind_ = Kind::Line;
  double length_ = 0.0;
  double max_curvature_ = 0.0;
  // Line: from a_ along direction_ to b_. Arc: centre (a_.x, a_.y), radius_, angles phi0_ + f dphi_, third
  // coordinate a_.z + f dz_ for f = s / length. Blend: the four control points, and where this piece starts along
  // the whole curve (a part of a blend, trimmed).
  Eigen::Vector3d a_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_ = Eigen::Vector3d::Zero();
  double offset_ = 0.0;
  Eigen::Vector3d direction_ = Eigen::Vector3d::Zero();
  double radius_ = 0.0;
  double phi0_ = 0.0;
  double dphi_ = 0.0;
  double dz_ = 0.0;
  std::array<Eigen::Vector3d, 4> control_{};
  std::array<double, kTable + 1> table_s_{};     // arc length at u = k / kTable
  std::array<double, kTable + 1> table_dsdu_{};  // |B'(u)| there
  std::array<double, kTable + 1> table_curvature_{};
};

}  // namespace arm
