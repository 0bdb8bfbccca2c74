#pragma once
// A path of several pieces, timed as one motion: a trapezoidal profile on each piece, at rest at both ends, at
// every corner and at every change of space, and flowing through every joint where the direction does not change
// (a blend) at the speed that both neighbours, the curvature and the deceleration ahead allow. Each piece lies in
// a space of the caller's (a tag: (x, y, alpha) or joint space, say) with that space's limits, and may be followed
// by a dwell at rest.
#include <Eigen/Core>

#include <array>
#include <optional>

#include "arm_math/path_piece.hpp"
#include "arm_math/trapezoidal_profile.hpp"

namespace arm {

struct PathSample {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();     // in the piece's space
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // d point / d tau
  double acceleration = 0.0;  // of the speed along the path, d|velocity|/d tau
  double progress = 1.0;  // 0..1 of the path's length
  int piece = 0;
};

// What a piece is run with.
struct PieceRun {
  ProfileLimits limits;      // of its space; limits.max_velocity may be lowered for this piece
  int tag = 0;               // its space: pieces of different tags never flow into each other
  int move = 0;              // the move it belongs to, in the caller's numbering
  double dwell_after_s = 0.0;  // at rest at its end before the next piece starts
};

class CompositePath {
 public:
  static constexpr int kBlendParts = 4;  // a blend's speed limit is set part by part: only its tightest part is slow
  static constexpr int kMaxPieces = 32 * (1 + kBlendParts);  // 32 moves, each with a blend

  void clear();
  // Appends a piece; false when the path is full.
  bool add(const PathPiece& piece, const PieceRun& run);
  // Times the path. A piece's speed is at most its limits' max velocity and, on a curve, the speed whose
  // centripetal acceleration v^2 k is its acceleration limit.
  void time();

  PathSample sample(double tau_s) const;
  double duration_s() const { return duration_s_; }
  int pieceCount() const { return count_; }
  const PathPiece& piece(int i) const { return pieces_[static_cast<size_t>(i)]; }
  const PieceRun& run(int i) const { return runs_[static_cast<size_t>(i)]; }
  double pieceStartTime(int i) const { return start_s_[static_cast<size_t>(i)]; }
  const TrapezoidalProfile& pieceProfile(int i) const { return profiles_[static_cast<size_t>(i)]; }
  Eigen::Vector3d start() const { return count_ > 0 ? pieces_[0].start() : Eigen::Vector3d::Zero(); }
  Eigen::Vector3d goal() const { return count_ > 0 ? pieces_[static_cast<size_t>(count_ - 1)].end() : Eigen::Vector3d::Zero(); }
  // Whether pieces i and i + 1 meet in one space with the same direction and no dwell, so the motion flows through.
  bool flowsInto(int i) const;

 private:
  std::array<PathPiece, kMaxPieces> pieces_{};
  std::array<PieceRun, kMaxPieces> runs_{};
  std::array<TrapezoidalProfile, kMaxPieces> profiles_{};
  std::array<double, kMaxPieces> start_s_{};
  std::array<double, kMaxPieces + 1> length_before_{};
  int count_ = 0;
  double duration_s_ = 0.0;
};

// One piece of a path to be built, with what happens at its end.
struct PlannedPiece {
  PathPiece piece;
  PieceRun run;
  double blend_radius = 0.0;  // the corner at its end is rounded within this distance of the corner point; 0: stop
};

// The blend that rounds the corner where `in` ends and `out` starts, from `cut` before the corner to `cut` after
// it (less, halved until the curve stays within `radius` of the corner point), and the cut it took. Nothing when
// there is no corner (the same direction), the path turns back on itself (more than 175 degrees), or no curve
// stays within the radius.
struct CornerBlend {
  PathPiece blend;
  double cut = 0.0;
};
std::optional<CornerBlend> cornerBlend(const PathPiece& in, const PathPiece& out, double cut, double radius);

// Builds and times `path` from the pieces, rounding each corner that has a blend radius, between two pieces of one
// space and without a dwell: each piece gives up to half its length to each of its corners, so that two blends
// never overlap; a corner that cannot be rounded within its radius (turning back, or too tight) becomes a stop.
// A blend belongs to the move after it, and is run in parts, each as fast as its own curvature allows. Returns
// false when the path has no room for all the pieces.
bool buildPath(const PlannedPiece* pieces, int count, CompositePath& path);

}  // namespace arm
