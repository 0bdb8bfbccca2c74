#pragma once
// The rigid-body model is linear in its parameters: tau = Y(q, w, a) pi. This gives Y in closed form, for the
// standard parameters pi (per link: m, m cx, m cy and the inertia about its joint; per joint: armature, viscous
// and Coulomb friction) and for the base parameters beta = K pi, the 17 combinations that the joint torques can
// tell apart (9 inertial ones with gravity, the armatures of joints 2 and 3, and the friction), with Y = Y_b K.
// Without gravity the columns of m1 cx1 + (m2 + m3) L1 and m1 cy1 are zero: nothing shows them. Nothing allocates.
#include <Eigen/Core>

#include <array>

#include "arm_math/rigid_body_model.hpp"

namespace arm {

inline constexpr int kStandardParameters = 21;
inline constexpr int kBaseParameters = 17;
using StandardParameters = Eigen::Matrix<double, kStandardParameters, 1>;
using BaseParameters = Eigen::Matrix<double, kBaseParameters, 1>;
using StandardRegressor = Eigen::Matrix<double, kNumJoints, kStandardParameters>;
using BaseRegressor = Eigen::Matrix<double, kNumJoints, kBaseParameters>;
using BaseProjection = Eigen::Matrix<double, kBaseParameters, kStandardParameters>;

// Where each parameter sits in pi: link k (0-based) has kLinkMass + 4 k, and so on.
inline constexpr int kLinkMass = 0, kLinkFirstMomentX = 1, kLinkFirstMomentY = 2, kLinkInertiaAboutJoint = 3;
inline constexpr int kArmature = 12, kViscous = 15, kCoulomb = 18;  // + joint
// Where each parameter sits in beta.
enum BaseParameter : int {
  kBaseInertia1 = 0,   // I1 + (m2 + m3) L1^2 + J1 (I: about the joint)
  kBaseInertia2,       // I2 + m3 L2^2
  kBaseInertia3,       // I3
  kBaseArmature2,      // J2
  kBaseArmature3,      // J3
  kBaseMomentX1,       // m1 cx1 + (m2 + m3) L1
  kBaseMomentY1,       // m1 cy1
  kBaseMomentX2,       // m2 cx2 + m3 L2
  kBaseMomentY2,       // m2 cy2
  kBaseMomentX3,       // m3 cx3
  kBaseMomentY3,       // m3 cy3
  kBaseViscous1,       // fv1..3, then fc1..3
  kBaseCoulomb1 = kBaseViscous1 + kNumJoints,
};

// The parameter's formula and its unit, for reports: "I1 + (m2+m3) L1^2 + J1 [kg m^2]".
const char* baseParameterName(int index);
const char* standardParameterName(int index);

// pi of an arm, and the arm of a pi. fromStandard needs every mass > 0; it keeps `shape`'s lengths, gravity and
// Coulomb smoothing.
StandardParameters standardParameters(const RigidBodyParams& params);
RigidBodyParams fromStandard(const StandardParameters& pi, const RigidBodyParams& shape);

class DynamicsRegressor {
 public:
  // The arm's lengths, gravity and Coulomb smoothing; its masses are not used.
  explicit DynamicsRegressor(const RigidBodyParams& shape);

  BaseRegressor base(const JointVector& q, const JointVector& w, const JointVector& a) const;
  StandardRegressor standard(const JointVector& q, const JointVector& w, const JointVector& a) const;
  const BaseProjection& projection() const { return projection_; }  // K: beta = K pi
  BaseParameters baseOf(const RigidBodyParams& params) const { return projection_ * standardParameters(params); }

 private:
  RigidBodyParams shape_;
  BaseProjection projection_;
};

}  // namespace arm
