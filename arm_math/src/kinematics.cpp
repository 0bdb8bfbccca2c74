#include "arm_math/kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "arm_math/angles.hpp"
#include "arm_math/rototranslation.hpp"

namespace arm {
namespace {

// |c2| may exceed 1 by this much from rounding alone; beyond it the target is out of reach.
constexpr double kCosineRoundingTolerance = 1e-9;

}  // namespace

Pose2d forwardKinematics(const ArmGeometry& geometry, const JointVector& q) {
  const double l1 = geometry.link_lengths_m[0];
  const double l2 = geometry.link_lengths_m[1];
  const double d = geometry.tcp_offset_m;
  const double q12 = q[0] + q[1];
  const double q123 = q12 + q[2];
  return {l1 * std::cos(q[0]) + l2 * std::cos(q12) + d * std::cos(q123),
          l1 * std::sin(q[0]) + l2 * std::sin(q12) + d * std::sin(q123),
          q123};
}

bool solveNear(const ArmGeometry& geometry, const Pose2d& pose, Elbow elbow, const JointVector& near, JointVector& q) {
  const IkResult ik = inverseKinematics(geometry, pose, near[0]);
  if (!ik.ok()) return false;
  const JointVector& solution = ik.solution(elbow).q;
  for (int i = 0; i < kNumJoints; ++i) q[i] = unwrapNear(solution[i], near[i]);
  return true;
}

ArmPoints armPoints(const ArmGeometry& geometry, const JointVector& q) {
  // Frame i sits on joint i; each link is a roto-translation from its parent frame.
  const auto base_to_1 = Rototranslation2d::make(q[0], 0.0, 0.0);
  const auto base_to_2 = base_to_1 * Rototranslation2d::make(q[1], geometry.link_lengths_m[0], 0.0);
  const auto base_to_3 = base_to_2 * Rototranslation2d::make(q[2], geometry.link_lengths_m[1], 0.0);
  ArmPoints points;
  points.elbow = base_to_2.origin();
  points.wrist = base_to_3.origin();
  points.tool = base_to_3.apply({geometry.tcp_offset_m, 0.0});
  return points;
}

IkResult inverseKinematics(const ArmGeometry& geometry, const Pose2d& pose, double q1_hint) {
  IkResult result;
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.alpha) ||
      !std::isfinite(q1_hint)) {
    result.error = IkError::NonFinite;
    return result;
  }
  const double l1 = geometry.link_lengths_m[0];
  const double l2 = geometry.link_lengths_m[1];
  const double d = geometry.tcp_offset_m;
  // With no tool offset (the lecture's pose) the wrist is the target: no sine and cosine to pay for.
  const double xw = d == 0.0 ? pose.x : pose.x - d * std::cos(pose.alpha);
  const double yw = d == 0.0 ? pose.y : pose.y - d * std::sin(pose.alpha);
  const double r2 = xw * xw + yw * yw;
  result.wrist_distance_m = std::isfinite(r2) ? std::sqrt(r2) : std::hypot(xw, yw);  // hypot only if r2 overflows

  double c2 = (r2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
  if (c2 > 1.0 + kCosineRoundingTolerance) {
    result.error = IkError::BeyondReach;
    return result;
  }
  if (c2 < -1.0 - kCosineRoundingTolerance) {
    result.error = IkError::InsideReach;
    return result;
  }
  c2 = std::clamp(c2, -1.0, 1.0);
  const double s2_magnitude = std::sqrt((1.0 - c2) * (1.0 + c2));  // better than 1 - c2^2 near |c2| = 1

  // The two branches differ only in the sign of s2, and atan2 is odd in its first argument: each atan2 is
  // computed once, for the elbow-down branch (s2 >= 0), and negated for elbow up.
  // atan2(+-0, -1) gives -pi / +pi: q2 stays inside (-pi, pi] for both branches.
  const double q2_down = s2_magnitude == 0.0 ? (c2 > 0.0 ? 0.0 : kPi) : std::atan2(s2_magnitude, c2);
  const double q2_up = s2_magnitude == 0.0 ? q2_down : -q2_down;
  const bool wrist_on_joint1 = xw == 0.0 && yw == 0.0;  // only reachable when L1 == L2; q1 is free
  const double wrist_angle = wrist_on_joint1 ? 0.0 : std::atan2(yw, xw);
  const double elbow_offset_down = std::atan2(l2 * s2_magnitude, l1 + l2 * c2);
  for (const Elbow elbow : {Elbow::Up, Elbow::Down}) {
    const bool up = elbow == Elbow::Up;
    const double q2 = up ? q2_up : q2_down;
    const double q1 = wrist_on_joint1 ? wrapToPi(q1_hint)
                                      : wrapToPi(wrist_angle - (up ? -elbow_offset_down : elbow_offset_down));
    IkSolution& solution = result.solutions[up ? 0 : 1];
    solution.elbow = elbow;
    solution.q = {q1, q2, wrapToPi(pose.alpha - q1 - q2)};
  }
  return result;
}

const char* toString(Elbow elbow) { return elbow == Elbow::Up ? "up" : "down"; }

const char* toString(ElbowChoice choice) {
  switch (choice) {
    case ElbowChoice::Default: return "default";
    case ElbowChoice::Up: return "up";
    case ElbowChoice::Down: return "down";
    case ElbowChoice::Nearest: return "nearest";
  }
  return "unknown";
}

std::string describe(const ArmGeometry& geometry, const IkResult& result) {
  const double l1 = geometry.link_lengths_m[0];
  const double l2 = geometry.link_lengths_m[1];
  char text[256];
  switch (result.error) {
    case IkError::None:
      return "reachable";
    case IkError::NonFinite:
      return "target is not finite (NaN or Inf)";
    case IkError::BeyondReach:
      std::snprintf(text, sizeof text,
                    "out of reach: the wrist (tool point minus tcp_offset %.4g m) is %.4f m from the base, "
                    "beyond the maximum reach L1 + L2 = %.4f m",
                    geometry.tcp_offset_m, result.wrist_distance_m, l1 + l2);
      return text;
    case IkError::InsideReach:
      std::snprintf(text, sizeof text,
                    "out of reach: the wrist is %.4f m from the base, inside the minimum reach |L1 - L2| = %.4f m",
                    result.wrist_distance_m, std::abs(l1 - l2));
      return text;
  }
  return "unknown IK error";
}

}  // namespace arm
