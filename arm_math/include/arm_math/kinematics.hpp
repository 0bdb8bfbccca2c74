#pragma once
// Direct and closed-form inverse kinematics of the 3-joint planar arm (DESIGN.md "The model").
#include <array>
#include <string>

#include "arm_math/types.hpp"

namespace arm {

struct ArmGeometry {
  std::array<double, kNumJoints> link_lengths_m{0.2, 0.2, 0.02};  // L3 acts in the dynamics only
  double tcp_offset_m = 0.0;  // d: tool point along the last link, measured from the wrist joint
};

// Joint positions in the base frame, from the chain of roto-translations.
struct ArmPoints {
  Eigen::Vector2d base{0.0, 0.0};
  Eigen::Vector2d elbow;  // joint 2
  Eigen::Vector2d wrist;  // joint 3
  Eigen::Vector2d tool;   // tool point, wrist + d along the last link
};

// X = L1 c1 + L2 c12 + d c123, Y = L1 s1 + L2 s12 + d s123, alpha = q1 + q2 + q3 (closed form).
Pose2d forwardKinematics(const ArmGeometry& geometry, const JointVector& q);

// The same pose through the roto-translation chain, with every joint position.
ArmPoints armPoints(const ArmGeometry& geometry, const JointVector& q);

// The lecture's code calls theta2 < 0 "elbow up".
enum class Elbow : signed char { Up = 1, Down = 2 };
// What a target asks for; Default resolves to the configured choice before IK.
enum class ElbowChoice : signed char { Default = 0, Up = 1, Down = 2, Nearest = 3 };

enum class IkError {
  None,
  NonFinite,       // a NaN or Inf in the target
  BeyondReach,     // the wrist is farther than L1 + L2
  InsideReach,     // the wrist is closer than |L1 - L2|
};

struct IkSolution {
  Elbow elbow = Elbow::Up;
  JointVector q = JointVector::Zero();  // q1, q2 in (-pi, pi]; q3 = alpha - q1 - q2, wrapped into (-pi, pi]
};

struct IkResult {
  IkError error = IkError::None;
  double wrist_distance_m = 0.0;         // |(Xw, Yw)|, to explain an error
  std::array<IkSolution, 2> solutions;   // [0] elbow up, [1] elbow down; equal at the singularity
  bool ok() const { return error == IkError::None; }
  const IkSolution& solution(Elbow elbow) const { return solutions[elbow == Elbow::Up ? 0 : 1]; }
};

// Closed-form IK, both elbow solutions. |c2| > 1 beyond rounding is an error, never a NaN.
// q1_hint is used when the wrist is exactly on joint 1 (L1 == L2), where q1 is free.
IkResult inverseKinematics(const ArmGeometry& geometry, const Pose2d& pose, double q1_hint = 0.0);

// IK of a pose on one branch, the angles unwrapped next to `near`. False if out of reach.
bool solveNear(const ArmGeometry& geometry, const Pose2d& pose, Elbow elbow, const JointVector& near, JointVector& q);

// The elbow branch a joint configuration is on.
inline Elbow elbowOf(const JointVector& q) { return q[1] < 0.0 ? Elbow::Up : Elbow::Down; }

const char* toString(Elbow elbow);
const char* toString(ElbowChoice choice);
// A sentence for the operator, e.g. "wrist at 0.512 m is beyond the reach of 0.400 m".
std::string describe(const ArmGeometry& geometry, const IkResult& result);

}  // namespace arm
