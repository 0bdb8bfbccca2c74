#pragma once
// What the kinematics tests share. Direct and inverse kinematics of the 3-joint planar arm (DESIGN.md "The model"):
//   X = L1 c1 + L2 c12 + d c123, Y = L1 s1 + L2 s12 + d s123, alpha = q1 + q2 + q3;
//   IK in closed form, two elbows, q2 < 0 is "elbow up".
#include <cmath>
#include <cstdint>

#include "arm_math/angles.hpp"
#include "arm_math/kinematics.hpp"

namespace arm {

constexpr double kHandTol = 1e-15;       // hand-worked values, a few ulps of 0.4
constexpr double kRoundTripTol = 1e-9;   // position [m] and angle [rad] after a round trip
constexpr std::uint32_t kSeed = 5489u;   // fixed: every run checks the same poses
constexpr int kRandomPoses = 5000;

inline ArmGeometry geometry(double l1, double l2, double tcp_offset) {
  ArmGeometry g;
  g.link_lengths_m = {l1, l2, 0.02};
  g.tcp_offset_m = tcp_offset;
  return g;
}

// |a - b| modulo 2 pi, in [0, pi].
inline double angleDistance(double a, double b) { return std::abs(wrapToPi(a - b)); }

inline bool allFinite(const IkResult& r) {
  return std::isfinite(r.wrist_distance_m) && r.solutions[0].q.allFinite() && r.solutions[1].q.allFinite();
}

}  // namespace arm
