#include "arm_math/composite_path.hpp"

#include <algorithm>
#include <cmath>

namespace arm {
namespace {

// Two unit directions this close count as one: the joint of a blend and its neighbours.
constexpr double kSameDirectionCos = 1.0 - 1e-6;
constexpr double kReversalCos = -0.996;  // cos 175 degrees: sharper than this, a corner stops instead
constexpr int kBlendCheckSamples = 64;
constexpr int kBlendAttempts = 8;  // each halves the cut
constexpr int kBlendParts = CompositePath::kBlendParts;

}  // namespace

void CompositePath::clear() {
  count_ = 0;
  duration_s_ = 0.0;
}

bool CompositePath::add(const PathPiece& piece, const PieceRun& run) {
  if (count_ >= kMaxPieces) return false;
  const auto i = static_cast<size_t>(count_++);
  pieces_[i] = piece;
  runs_[i] = run;
  return true;
}

bool CompositePath::flowsInto(int i) const {
  if (i < 0 || i + 1 >= count_) return false;
  const auto k = static_cast<size_t>(i);
  const PathPiece& a = pieces_[k];
  const PathPiece& b = pieces_[k + 1];
  if (a.length() <= 0.0 || b.length() <= 0.0 || runs_[k].tag != runs_[k + 1].tag || runs_[k].dwell_after_s > 0.0) {
    return false;
  }
  return a.tangent(a.length()).dot(b.tangent(0.0)) >= kSameDirectionCos;
}

void CompositePath::time() {
  std::array<double, kMaxPieces> v_piece{};
  for (int i = 0; i < count_; ++i) {
    const auto k = static_cast<size_t>(i);
    const ProfileLimits& l = runs_[k].limits;
    const double curvature = pieces_[k].maxCurvature();
    v_piece[k] = l.max_velocity;
    if (curvature > 0.0) v_piece[k] = std::min(v_piece[k], std::sqrt(std::min(l.acceleration, l.deceleration) / curvature));
  }
  // The speed at each joint j (the start of piece j): the slower neighbour's, zero at a corner and at both ends; then
  // lowered so that the pieces after it can still slow down in time (backward pass) and those before it can reach
  // it (forward pass).
  std::array<double, kMaxPieces + 1> v_joint{};
  for (int j = 0; j + 1 < count_; ++j) {
    const auto k = static_cast<size_t>(j);
    v_joint[k + 1] = flowsInto(j) ? std::min(v_piece[k], v_piece[k + 1]) : 0.0;
  }
  for (int i = count_ - 1; i >= 0; --i) {
    const auto k = static_cast<size_t>(i);
    const double reach = 2.0 * runs_[k].limits.deceleration * pieces_[k].length();
    v_joint[k] = std::min(v_joint[k], std::sqrt(v_joint[k + 1] * v_joint[k + 1] + reach));
  }
  for (int i = 0; i < count_; ++i) {
    const auto k = static_cast<size_t>(i);
    const double reach = 2.0 * runs_[k].limits.acceleration * pieces_[k].length();
    v_joint[k + 1] = std::min(v_joint[k + 1], std::sqrt(v_joint[k] * v_joint[k] + reach));
  }
  double t = 0.0;
  double length = 0.0;
  for (int i = 0; i < count_; ++i) {
    const auto k = static_cast<size_t>(i);
    ProfileLimits limits = runs_[k].limits;
    limits.max_velocity = std::max({v_piece[k], v_joint[k], v_joint[k + 1]});
    profiles_[k] = TrapezoidalProfile(pieces_[k].length(), limits, v_joint[k], v_joint[k + 1]);
    start_s_[k] = t;
    length_before_[k] = length;
    t += profiles_[k].duration_s() + runs_[k].dwell_after_s;
    length += pieces_[k].length();
  }
  length_before_[static_cast<size_t>(count_)] = length;
  duration_s_ = t;
}

PathSample CompositePath::sample(double tau_s) const {
  PathSample out;
  if (count_ == 0) return out;
  // The piece running at tau: the last one that has started.
  const auto begin = start_s_.begin();
  const int i = std::max(0, static_cast<int>(std::upper_bound(begin, begin + count_, tau_s) - begin) - 1);
  const auto k = static_cast<size_t>(i);
  const ProfileSample s = profiles_[k].sample(tau_s - start_s_[k]);  // past its end: at rest there (a dwell)
  out.point = pieces_[k].point(s.position);
  out.velocity = pieces_[k].tangent(s.position) * s.velocity;
  out.acceleration = s.acceleration;
  out.piece = i;
  const double total = length_before_[static_cast<size_t>(count_)];
  out.progress = tau_s >= duration_s_ ? 1.0 : total > 0.0 ? std::clamp((length_before_[k] + s.position) / total, 0.0, 1.0) : 0.0;
  return out;
}

std::optional<CornerBlend> cornerBlend(const PathPiece& in, const PathPiece& out, double cut, double radius) {
  if (cut <= 0.0 || in.length() <= 0.0 || out.length() <= 0.0) return std::nullopt;
  const double turn = in.tangent(in.length()).dot(out.tangent(0.0));
  if (turn >= kSameDirectionCos || turn <= kReversalCos) return std::nullopt;
  const Eigen::Vector3d corner = in.end();
  for (int attempt = 0; attempt < kBlendAttempts; ++attempt, cut *= 0.5) {
    const double s_in = std::max(in.length() - cut, 0.0);
    const double s_out = std::min(cut, out.length());
    PathPiece blend = PathPiece::blend(in.point(s_in), in.tangent(s_in), out.point(s_out), out.tangent(s_out),
                                       2.0 * cut / 3.0);
    bool inside = true;
    for (int k = 0; k <= kBlendCheckSamples && inside; ++k) {
      inside = (blend.point(blend.length() * k / kBlendCheckSamples) - corner).norm() <= radius;
    }
    if (inside) return CornerBlend{blend, cut};
  }
  return std::nullopt;
}

bool buildPath(const PlannedPiece* pieces, int count, CompositePath& path) {
  path.clear();
  if (count > CompositePath::kMaxPieces) return false;
  // Piece by piece: the blend at its end is made first, for the cut it takes off the piece's end; the cut the
  // previous blend took off its start is carried over. One blend is held at a time (a piece is 2 kB).
  double start_cut = 0.0;
  std::optional<CornerBlend> blend;
  for (int i = 0; i < count; ++i) {
    const auto k = static_cast<size_t>(i);
    const PlannedPiece& p = pieces[k];
    blend.reset();
    if (i + 1 < count && p.blend_radius > 0.0 && p.run.tag == pieces[k + 1].run.tag && p.run.dwell_after_s <= 0.0) {
      const PlannedPiece& next = pieces[k + 1];
      const double cut = std::min({p.blend_radius, 0.5 * p.piece.length(), 0.5 * next.piece.length()});
      blend = cornerBlend(p.piece, next.piece, cut, p.blend_radius);
    }
    const double end_cut = blend ? blend->cut : 0.0;
    const double length = p.piece.length();
    const bool trimmed = start_cut > 0.0 || end_cut > 0.0;
    if (!path.add(trimmed ? p.piece.trimmed(start_cut, std::max(length - end_cut, start_cut)) : p.piece, p.run)) {
      return false;
    }
    start_cut = end_cut;
    if (!blend) continue;
    const PlannedPiece& next = pieces[k + 1];
    PieceRun run = next.run;
    run.dwell_after_s = 0.0;
    run.limits.max_velocity = std::min(p.run.limits.max_velocity, next.run.limits.max_velocity);
    const PathPiece& curve = blend->blend;
    for (int part = 0; part < kBlendParts; ++part) {
      const double s0 = curve.length() * part / kBlendParts;
      const double s1 = part + 1 == kBlendParts ? curve.length() : curve.length() * (part + 1) / kBlendParts;
      if (!path.add(curve.trimmed(s0, s1), run)) return false;
    }
  }
  path.time();
  return true;
}

}  // namespace arm
