#include "arm_math/dynamics_regressor.hpp"

#include <cmath>

namespace arm {

namespace {

constexpr std::array<const char*, kBaseParameters> kBaseNames{
    "I1 + (m2+m3) L1^2 + J1 [kg m^2]", "I2 + m3 L2^2 [kg m^2]", "I3 [kg m^2]", "J2 [kg m^2]", "J3 [kg m^2]",
    "m1 cx1 + (m2+m3) L1 [kg m]", "m1 cy1 [kg m]", "m2 cx2 + m3 L2 [kg m]", "m2 cy2 [kg m]", "m3 cx3 [kg m]",
    "m3 cy3 [kg m]", "fv1 [N m s/rad]", "fv2 [N m s/rad]", "fv3 [N m s/rad]", "fc1 [N m]", "fc2 [N m]",
    "fc3 [N m]"};

constexpr std::array<const char*, kStandardParameters> kStandardNames{
    "m1 [kg]", "m1 cx1 [kg m]", "m1 cy1 [kg m]", "I1 [kg m^2]", "m2 [kg]", "m2 cx2 [kg m]", "m2 cy2 [kg m]",
    "I2 [kg m^2]", "m3 [kg]", "m3 cx3 [kg m]", "m3 cy3 [kg m]", "I3 [kg m^2]", "J1 [kg m^2]", "J2 [kg m^2]",
    "J3 [kg m^2]", "fv1 [N m s/rad]", "fv2 [N m s/rad]", "fv3 [N m s/rad]", "fc1 [N m]", "fc2 [N m]",
    "fc3 [N m]"};

constexpr int link(int k, int which) { return 4 * k + which; }

}  // namespace

const char* baseParameterName(int index) {
  return index >= 0 && index < kBaseParameters ? kBaseNames[static_cast<size_t>(index)] : "?";
}

const char* standardParameterName(int index) {
  return index >= 0 && index < kStandardParameters ? kStandardNames[static_cast<size_t>(index)] : "?";
}

StandardParameters standardParameters(const RigidBodyParams& params) {
  StandardParameters pi;
  for (int k = 0; k < kNumJoints; ++k) {
    const RigidLink& b = params.links[static_cast<size_t>(k)];
    pi[link(k, kLinkMass)] = b.mass_kg;
    pi[link(k, kLinkFirstMomentX)] = b.mass_kg * b.com_m;
    pi[link(k, kLinkFirstMomentY)] = b.mass_kg * b.com_y_m;
    pi[link(k, kLinkInertiaAboutJoint)] = b.inertia_kg_m2 + b.mass_kg * (b.com_m * b.com_m + b.com_y_m * b.com_y_m);
    pi[kArmature + k] = params.armature_kg_m2[k];
    pi[kViscous + k] = params.viscous_Nm_s_rad[k];
    pi[kCoulomb + k] = params.coulomb_Nm[k];
  }
  return pi;
}

RigidBodyParams fromStandard(const StandardParameters& pi, const RigidBodyParams& shape) {
  RigidBodyParams p = shape;
  for (int k = 0; k < kNumJoints; ++k) {
    RigidLink& b = p.links[static_cast<size_t>(k)];
    b.mass_kg = pi[link(k, kLinkMass)];
    b.com_m = pi[link(k, kLinkFirstMomentX)] / b.mass_kg;
    b.com_y_m = pi[link(k, kLinkFirstMomentY)] / b.mass_kg;
    b.inertia_kg_m2 = pi[link(k, kLinkInertiaAboutJoint)] - b.mass_kg * (b.com_m * b.com_m + b.com_y_m * b.com_y_m);
    p.armature_kg_m2[k] = pi[kArmature + k];
    p.viscous_Nm_s_rad[k] = pi[kViscous + k];
    p.coulomb_Nm[k] = pi[kCoulomb + k];
  }
  return p;
}

DynamicsRegressor::DynamicsRegressor(const RigidBodyParams& shape) : shape_(shape) {
  const double l1 = shape.link_lengths_m[0], l2 = shape.link_lengths_m[1];
  BaseProjection& k = projection_;
  k.setZero();
  const int m2 = link(1, kLinkMass), m3 = link(2, kLinkMass);
  k(kBaseInertia1, link(0, kLinkInertiaAboutJoint)) = 1.0;
  k(kBaseInertia1, m2) = l1 * l1;
  k(kBaseInertia1, m3) = l1 * l1;
  k(kBaseInertia1, kArmature + 0) = 1.0;
  k(kBaseInertia2, link(1, kLinkInertiaAboutJoint)) = 1.0;
  k(kBaseInertia2, m3) = l2 * l2;
  k(kBaseInertia3, link(2, kLinkInertiaAboutJoint)) = 1.0;
  k(kBaseArmature2, kArmature + 1) = 1.0;
  k(kBaseArmature3, kArmature + 2) = 1.0;
  k(kBaseMomentX1, link(0, kLinkFirstMomentX)) = 1.0;
  k(kBaseMomentX1, m2) = l1;
  k(kBaseMomentX1, m3) = l1;
  k(kBaseMomentY1, link(0, kLinkFirstMomentY)) = 1.0;
  k(kBaseMomentX2, link(1, kLinkFirstMomentX)) = 1.0;
  k(kBaseMomentX2, m3) = l2;
  k(kBaseMomentY2, link(1, kLinkFirstMomentY)) = 1.0;
  k(kBaseMomentX3, link(2, kLinkFirstMomentX)) = 1.0;
  k(kBaseMomentY3, link(2, kLinkFirstMomentY)) = 1.0;
  for (int j = 0; j < kNumJoints; ++j) {
    k(kBaseViscous1 + j, kViscous + j) = 1.0;
    k(kBaseCoulomb1 + j, kCoulomb + j) = 1.0;
  }
}

BaseRegressor DynamicsRegressor::base(const JointVector& q, const JointVector& w, const JointVector& a) const {
  // Lagrange's equations in the absolute link angles theta_k give a generalised force Q_k per link; the joint
  // torques are tau_i = sum_(k >= i) Q_k. A link's first moment (hx, hy) couples it with each link before it:
  // for links i < j, phi = theta_j - theta_i, hx adds l_i (cos(phi) abar_j - sin(phi) wbar_j^2) to Q_i and
  // l_i (cos(phi) abar_i + sin(phi) wbar_i^2) to Q_j; hy the same with cos -> -sin, sin -> cos. Gravity adds
  // g (hx cos(theta_j) - hy sin(theta_j)) to Q_j.
  const double l1 = shape_.link_lengths_m[0], l2 = shape_.link_lengths_m[1], g = shape_.gravity_m_s2;
  const double t1 = q[0], t2 = q[0] + q[1], t3 = q[0] + q[1] + q[2];
  const double ab1 = a[0], ab2 = a[0] + a[1], ab3 = a[0] + a[1] + a[2];
  const double wb1 = w[0], wb2 = w[0] + w[1], wb3 = w[0] + w[1] + w[2];
  const double c2 = std::cos(q[1]), s2 = std::sin(q[1]), c3 = std::cos(q[2]), s3 = std::sin(q[2]);
  const double c23 = std::cos(q[1] + q[2]), s23 = std::sin(q[1] + q[2]);
  BaseRegressor y = BaseRegressor::Zero();
  // The column of a parameter that adds (Q1, Q2, Q3) to the links' generalised forces.
  auto column = [&y](int index, double q1, double q2, double q3) {
    y(0, index) = q1 + q2 + q3;
    y(1, index) = q2 + q3;
    y(2, index) = q3;
  };
  column(kBaseInertia1, ab1, 0.0, 0.0);
  column(kBaseInertia2, 0.0, ab2, 0.0);
  column(kBaseInertia3, 0.0, 0.0, ab3);
  y(1, kBaseArmature2) = a[1];
  y(2, kBaseArmature3) = a[2];
  column(kBaseMomentX1, g * std::cos(t1), 0.0, 0.0);
  column(kBaseMomentY1, -g * std::sin(t1), 0.0, 0.0);
  column(kBaseMomentX2, l1 * (c2 * ab2 - s2 * wb2 * wb2), l1 * (c2 * ab1 + s2 * wb1 * wb1) + g * std::cos(t2), 0.0);
  column(kBaseMomentY2, l1 * (-s2 * ab2 - c2 * wb2 * wb2), l1 * (-s2 * ab1 + c2 * wb1 * wb1) - g * std::sin(t2), 0.0);
  column(kBaseMomentX3, l1 * (c23 * ab3 - s23 * wb3 * wb3), l2 * (c3 * ab3 - s3 * wb3 * wb3),
         l1 * (c23 * ab1 + s23 * wb1 * wb1) + l2 * (c3 * ab2 + s3 * wb2 * wb2) + g * std::cos(t3));
  column(kBaseMomentY3, l1 * (-s23 * ab3 - c23 * wb3 * wb3), l2 * (-s3 * ab3 - c3 * wb3 * wb3),
         l1 * (-s23 * ab1 + c23 * wb1 * wb1) + l2 * (-s3 * ab2 + c3 * wb2 * wb2) - g * std::sin(t3));
  for (int j = 0; j < kNumJoints; ++j) {
    y(j, kBaseViscous1 + j) = w[j];
    y(j, kBaseCoulomb1 + j) = std::tanh(w[j] / shape_.coulomb_smoothing_rad_s);
  }
  return y;
}

StandardRegressor DynamicsRegressor::standard(const JointVector& q, const JointVector& w,
                                              const JointVector& a) const {
  return base(q, w, a) * projection_;
}

}  // namespace arm
