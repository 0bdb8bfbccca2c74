#include "arm_math/path_piece.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

#include "arm_math/angles.hpp"

namespace arm {
namespace {

// The angle of (x, y) around the centre, in [0, 2 pi).
double angleAround(const Eigen::Vector2d& centre, const Eigen::Vector2d& p) {
  const double a = std::atan2(p.y() - centre.y(), p.x() - centre.x());
  return a < 0.0 ? a + kTwoPi : a;
}

double ccwFrom(double from, double to) {
  const double d = std::fmod(to - from, kTwoPi);
  return d < 0.0 ? d + kTwoPi : d;
}

}  // namespace

PathPiece PathPiece::line(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  PathPiece p;
  p.kind_ = Kind::Line;
  p.a_ = from;
  p.b_ = to;
  p.length_ = (to - from).norm();
  p.direction_ = p.length_ > 0.0 ? Eigen::Vector3d((to - from) / p.length_) : Eigen::Vector3d::Zero();
  return p;
}

std::optional<PathPiece> PathPiece::arc(const Eigen::Vector3d& from, const Eigen::Vector2d& via, const Eigen::Vector3d& to) {
  const Eigen::Vector2d a = from.head<2>();
  const Eigen::Vector2d b = via;
  const Eigen::Vector2d c = to.head<2>();
  const double span = std::max({(b - a).norm(), (c - b).norm(), (c - a).norm()});
  const double cross = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
  // Twice the triangle's area against its longest side squared: below this the circle is a line, or huge.
  if (span <= 0.0 || std::abs(cross) < 1e-6 * span * span || (b - a).norm() < 1e-9 || (c - b).norm() < 1e-9 ||
      (c - a).norm() < 1e-9) {
    return std::nullopt;
  }
  // The circumcentre.
  const double d = 2.0 * cross;
  const double a2 = a.squaredNorm(), b2 = b.squaredNorm(), c2 = c.squaredNorm();
  const Eigen::Vector2d centre((a2 * (b.y() - c.y()) + b2 * (c.y() - a.y()) + c2 * (a.y() - b.y())) / d,
                               (a2 * (c.x() - b.x()) + b2 * (a.x() - c.x()) + c2 * (b.x() - a.x())) / d);
  PathPiece p;
  p.kind_ = Kind::Arc;
  p.radius_ = (a - centre).norm();
  p.phi0_ = angleAround(centre, a);
  const double to_end = ccwFrom(p.phi0_, angleAround(centre, c));
  const double to_via = ccwFrom(p.phi0_, angleAround(centre, b));
  // Counter-clockwise if the via point comes first that way, clockwise otherwise.
  p.dphi_ = to_via < to_end ? to_end : to_end - kTwoPi;
  p.a_ = Eigen::Vector3d(centre.x(), centre.y(), from.z());
  p.dz_ = to.z() - from.z();
  p.length_ = std::hypot(p.radius_ * p.dphi_, p.dz_);
  // A helix of radius R and pitch c = dz / dphi has curvature R / (R^2 + c^2).
  const double pitch = p.dz_ / p.dphi_;
  p.max_curvature_ = p.radius_ / (p.radius_ * p.radius_ + pitch * pitch);
  return p;
}

PathPiece PathPiece::blend(const Eigen::Vector3d& p0, const Eigen::Vector3d& t0, const Eigen::Vector3d& p3,
                           const Eigen::Vector3d& t3, double reach) {
  PathPiece p;
  p.kind_ = Kind::Blend;
  p.control_ = {p0, p0 + reach * t0, p3 - reach * t3, p3};
  // Arc length by Simpson's rule on each interval, and the curvature at every node.
  double s = 0.0;
  for (int k = 0; k <= kTable; ++k) {
    const double u = static_cast<double>(k) / kTable;
    if (k > 0) {
      const double u0 = static_cast<double>(k - 1) / kTable;
      s += (u - u0) / 6.0 *
           (p.bezierDerivative(u0).norm() + 4.0 * p.bezierDerivative(0.5 * (u0 + u)).norm() + p.bezierDerivative(u).norm());
    }
    p.table_s_[static_cast<size_t>(k)] = s;
    const Eigen::Vector3d d1 = p.bezierDerivative(u);
    p.table_dsdu_[static_cast<size_t>(k)] = d1.norm();
    const Eigen::Vector3d d2 = 6.0 * (1.0 - u) * (p.control_[2] - 2.0 * p.control_[1] + p.control_[0]) +
                               6.0 * u * (p.control_[3] - 2.0 * p.control_[2] + p.control_[1]);
    const double speed = d1.norm();
    const double curvature = speed > 0.0 ? d1.cross(d2).norm() / (speed * speed * speed) : 0.0;
    p.table_curvature_[static_cast<size_t>(k)] = curvature;
    p.max_curvature_ = std::max(p.max_curvature_, curvature);
  }
  p.length_ = s;
  return p;
}

PathPiece PathPiece::trimmed(double s0, double s1) const {
  s0 = std::clamp(s0, 0.0, length_);
  s1 = std::clamp(s1, s0, length_);
  if (kind_ == Kind::Line) return line(point(s0), point(s1));
  PathPiece p = *this;
  if (kind_ == Kind::Blend) {
    // The same curve from s0 to s1, with the curvature of that part (and its nodes on either side).
    p.offset_ = offset_ + s0;
    p.length_ = s1 - s0;
    p.max_curvature_ = 0.0;
    for (int k = 0; k <= kTable; ++k) {
      const auto i = static_cast<size_t>(k);
      const bool before = k < kTable && table_s_[i + 1] < p.offset_;
      const bool after = k > 0 && table_s_[i - 1] > p.offset_ + p.length_;
      if (!before && !after) p.max_curvature_ = std::max(p.max_curvature_, table_curvature_[i]);
    }
    return p;
  }
  // An arc: the same circle over a part of its angle.
  const double f0 = length_ > 0.0 ? s0 / length_ : 0.0;
  const double f1 = length_ > 0.0 ? s1 / length_ : 0.0;
  p.phi0_ = phi0_ + f0 * dphi_;
  p.dphi_ = (f1 - f0) * dphi_;
  p.a_.z() = a_.z() + f0 * dz_;
  p.dz_ = (f1 - f0) * dz_;
  p.length_ = s1 - s0;
  return p;
}

Eigen::Vector3d PathPiece::point(double s) const {
  s = std::clamp(s, 0.0, length_);
  switch (kind_) {
    case Kind::Line: return s >= length_ ? b_ : Eigen::Vector3d(a_ + direction_ * s);  // the exact end
    case Kind::Arc: {
      const double f = length_ > 0.0 ? s / length_ : 0.0;
      const double phi = phi0_ + f * dphi_;
      return {a_.x() + radius_ * std::cos(phi), a_.y() + radius_ * std::sin(phi), a_.z() + f * dz_};
    }
    case Kind::Blend: return bezier(bezierParameter(offset_ + s));
  }
  return a_;
}

Eigen::Vector3d PathPiece::tangent(double s) const {
  if (length_ <= 0.0) return Eigen::Vector3d::Zero();
  s = std::clamp(s, 0.0, length_);
  switch (kind_) {
    case Kind::Line: return direction_;
    case Kind::Arc: {
      const double phi = phi0_ + s / length_ * dphi_;
      return Eigen::Vector3d(-radius_ * std::sin(phi) * dphi_, radius_ * std::cos(phi) * dphi_, dz_) / length_;
    }
    case Kind::Blend: return bezierDerivative(bezierParameter(offset_ + s)).normalized();
  }
  return direction_;
}

Eigen::Vector3d PathPiece::bezier(double u) const {
  const double v = 1.0 - u;
  return v * v * v * control_[0] + 3.0 * v * v * u * control_[1] + 3.0 * v * u * u * control_[2] + u * u * u * control_[3];
}

Eigen::Vector3d PathPiece::bezierDerivative(double u) const {
  const double v = 1.0 - u;
  return 3.0 * v * v * (control_[1] - control_[0]) + 6.0 * v * u * (control_[2] - control_[1]) +
         3.0 * u * u * (control_[3] - control_[2]);
}

double PathPiece::bezierParameter(double s) const {
  if (s <= 0.0) return 0.0;
  if (s >= table_s_[kTable]) return 1.0;
  const auto it = std::upper_bound(table_s_.begin(), table_s_.end(), s);
  const auto k = static_cast<size_t>(std::clamp<long>(it - table_s_.begin() - 1, 0, kTable - 1));
  // Cubic Hermite of u(s) over the interval, with du/ds = 1 / |B'(u)| at both nodes: u is C1 in s, so the speed
  // along the blend has no jump at the nodes.
  const double s0 = table_s_[k], s1 = table_s_[k + 1];
  const double h = s1 - s0;
  const double u0 = static_cast<double>(k) / kTable, u1 = static_cast<double>(k + 1) / kTable;
  if (h <= 0.0) return u0;
  const double m0 = table_dsdu_[k] > 0.0 ? h / table_dsdu_[k] : u1 - u0;
  const double m1 = table_dsdu_[k + 1] > 0.0 ? h / table_dsdu_[k + 1] : u1 - u0;
  const double x = (s - s0) / h;
  const double x2 = x * x, x3 = x2 * x;
  const double u = (2 * x3 - 3 * x2 + 1) * u0 + (x3 - 2 * x2 + x) * m0 + (-2 * x3 + 3 * x2) * u1 + (x3 - x2) * m1;
  return std::clamp(u, u0, u1);
}

}  // namespace arm
