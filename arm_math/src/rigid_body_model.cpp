#include "arm_math/rigid_body_model.hpp"

#include <cmath>
#include <Eigen/Cholesky>

namespace arm {

RigidBodyParams RigidBodyParams::lectureArm(const std::array<double, kNumJoints>& link_lengths_m, double m2_kg,
                                            double m3_kg, double m_end_kg, double gravity_m_s2) {
  RigidBodyParams p;
  p.link_lengths_m = link_lengths_m;
  p.links = {RigidLink{m2_kg, link_lengths_m[0], 0.0}, RigidLink{m3_kg, link_lengths_m[1], 0.0},
             RigidLink{m_end_kg, link_lengths_m[2], 0.0}};
  p.gravity_m_s2 = gravity_m_s2;
  return p;
}

RigidBodyParams RigidBodyParams::withPayload(double payload_kg) const {
  RigidBodyParams p = *this;
  RigidLink& last = p.links[2];
  const double mass = last.mass_kg + payload_kg;
  if (payload_kg == 0.0 || mass <= 0.0) return p;
  const double tip = link_lengths_m[2];
  // The combined body's centre of mass, and its inertia about it (parallel axis theorem).
  const double com_x = (last.mass_kg * last.com_m + payload_kg * tip) / mass;
  const double com_y = last.mass_kg * last.com_y_m / mass;
  auto squared = [](double x, double y) { return x * x + y * y; };
  last.inertia_kg_m2 += last.mass_kg * squared(last.com_m - com_x, last.com_y_m - com_y) +
                        payload_kg * squared(tip - com_x, com_y);
  last.mass_kg = mass;
  last.com_m = com_x;
  last.com_y_m = com_y;
  return p;
}

RigidBodyDynamics::RigidBodyDynamics(const RigidBodyParams& params) : params_(params) {
  const auto& [l1, l2, l3] = params.link_lengths_m;
  (void)l3;
  const RigidLink& b1 = params.links[0];
  const RigidLink& b2 = params.links[1];
  const RigidLink& b3 = params.links[2];
  const double m1 = b1.mass_kg, m2 = b2.mass_kg, m3 = b3.mass_kg;
  // Each link's inertia about its joint (parallel axis theorem).
  auto about_joint = [](const RigidLink& b) {
    return b.inertia_kg_m2 + b.mass_kg * (b.com_m * b.com_m + b.com_y_m * b.com_y_m);
  };
  a3_ = about_joint(b3);
  a2_ = about_joint(b2) + m3 * l2 * l2 + a3_;
  a1_ = about_joint(b1) + (m2 + m3) * l1 * l1 + a2_;
  k1_ = m1 * b1.com_m + (m2 + m3) * l1;
  k2_ = m2 * b2.com_m + m3 * l2;
  k3_ = m3 * b3.com_m;
  ky1_ = m1 * b1.com_y_m;
  ky2_ = m2 * b2.com_y_m;
  ky3_ = m3 * b3.com_y_m;
  b12_ = l1 * k2_;
  b13_ = l1 * k3_;
  b23_ = l2 * k3_;
  d12_ = l1 * ky2_;
  d13_ = l1 * ky3_;
  d23_ = l2 * ky3_;
}

RigidBodyDynamics::Trig::Trig(const JointVector& q) {
  s1 = std::sin(q[0]);
  c1 = std::cos(q[0]);
  s2 = std::sin(q[1]);
  c2 = std::cos(q[1]);
  s3 = std::sin(q[2]);
  c3 = std::cos(q[2]);
  c23 = c2 * c3 - s2 * s3;
  s23 = s2 * c3 + c2 * s3;
  c12 = c1 * c2 - s1 * s2;
  s12 = s1 * c2 + c1 * s2;
  c123 = c12 * c3 - s12 * s3;
  s123 = s12 * c3 + c12 * s3;
}

JointMatrix RigidBodyDynamics::massMatrix(const JointVector& q) const { return massMatrix(Trig(q)); }

JointMatrix RigidBodyDynamics::massMatrix(const Trig& t) const {
  const double e12 = b12_ * t.c2 - d12_ * t.s2, e13 = b13_ * t.c23 - d13_ * t.s23, e23 = b23_ * t.c3 - d23_ * t.s3;
  const JointVector& armature = params_.armature_kg_m2;
  JointMatrix m;
  m(0, 0) = a1_ + armature[0] + 2.0 * (e12 + e13 + e23);
  m(0, 1) = a2_ + e12 + e13 + 2.0 * e23;
  m(0, 2) = a3_ + e13 + e23;
  m(1, 1) = a2_ + armature[1] + 2.0 * e23;
  m(1, 2) = a3_ + e23;
  m(2, 2) = a3_ + armature[2];
  m(1, 0) = m(0, 1);
  m(2, 0) = m(0, 2);
  m(2, 1) = m(1, 2);
  return m;
}

JointMatrix RigidBodyDynamics::massMatrixDerivative(const JointVector& q, int k) const {
  // d e12 / dq2 = -h12, d e13 / dq2 = d e13 / dq3 = -h13, d e23 / dq3 = -h23.
  const Trig t(q);
  const double h12 = b12_ * t.s2 + d12_ * t.c2, h13 = b13_ * t.s23 + d13_ * t.c23, h23 = b23_ * t.s3 + d23_ * t.c3;
  JointMatrix d = JointMatrix::Zero();
  if (k == 1) {
    d(0, 0) = -2.0 * (h12 + h13);
    d(0, 1) = -(h12 + h13);
    d(0, 2) = -h13;
  } else if (k == 2) {
    d(0, 0) = -2.0 * (h13 + h23);
    d(0, 1) = -(h13 + 2.0 * h23);
    d(0, 2) = -(h13 + h23);
    d(1, 1) = -2.0 * h23;
    d(1, 2) = -h23;
  }
  d(1, 0) = d(0, 1);
  d(2, 0) = d(0, 2);
  d(2, 1) = d(1, 2);
  return d;
}

JointMatrix RigidBodyDynamics::coriolisMatrix(const JointVector& q, const JointVector& w) const {
  // C_ij = sum_k 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) w_k, with dM/dq1 = 0.
  const JointMatrix d[kNumJoints] = {JointMatrix::Zero(), massMatrixDerivative(q, 1), massMatrixDerivative(q, 2)};
  JointMatrix c = JointMatrix::Zero();
  for (int i = 0; i < kNumJoints; ++i) {
    for (int j = 0; j < kNumJoints; ++j) {
      for (int k = 0; k < kNumJoints; ++k) c(i, j) += 0.5 * (d[k](i, j) + d[j](i, k) - d[i](j, k)) * w[k];
    }
  }
  return c;
}

JointVector RigidBodyDynamics::coriolis(const JointVector& q, const JointVector& w) const {
  return coriolis(Trig(q), w);
}

JointVector RigidBodyDynamics::coriolis(const Trig& t, const JointVector& w) const {
  // The closed form of C(q, w) w for this chain: only products of speeds with the sines of q2, q3, q2 + q3.
  const double w1 = w[0], w12 = w[0] + w[1], w123 = w[0] + w[1] + w[2];
  const double h12 = b12_ * t.s2 + d12_ * t.c2, h13 = b13_ * t.s23 + d13_ * t.c23, h23 = b23_ * t.s3 + d23_ * t.c3;
  // Each term is a centripetal force of an outer body felt at an inner joint, or the reverse.
  return {-h12 * (w12 * w12 - w1 * w1) - h13 * (w123 * w123 - w1 * w1) - h23 * (w123 * w123 - w12 * w12),
          h12 * w1 * w1 + h13 * w1 * w1 - h23 * (w123 * w123 - w12 * w12),
          h13 * w1 * w1 + h23 * w12 * w12};
}

JointVector RigidBodyDynamics::gravity(const JointVector& q) const { return gravity(Trig(q)); }

JointVector RigidBodyDynamics::gravity(const Trig& t) const {
  const double g = params_.gravity_m_s2;
  const double g1 = k1_ * t.c1 - ky1_ * t.s1, g2 = k2_ * t.c12 - ky2_ * t.s12, g3 = k3_ * t.c123 - ky3_ * t.s123;
  return {g * (g1 + g2 + g3), g * (g2 + g3), g * g3};
}

JointVector RigidBodyDynamics::friction(const JointVector& w) const {
  JointVector f;
  const double smoothing = params_.coulomb_smoothing_rad_s;
  for (int i = 0; i < kNumJoints; ++i) {
    f[i] = params_.viscous_Nm_s_rad[i] * w[i] + params_.coulomb_Nm[i] * std::tanh(w[i] / smoothing);
  }
  return f;
}

JointVector RigidBodyDynamics::forwardDynamics(const JointVector& q, const JointVector& w,
                                               const JointVector& torque_Nm) const {
  const Trig t(q);
  return massMatrix(t).llt().solve(torque_Nm - coriolis(t, w) - gravity(t) - friction(w));
}

JointVector RigidBodyDynamics::inverseDynamics(const JointVector& q, const JointVector& w,
                                               const JointVector& acceleration) const {
  const Trig t(q);
  return massMatrix(t) * acceleration + coriolis(t, w) + gravity(t) + friction(w);
}

double RigidBodyDynamics::kineticEnergy(const JointVector& q, const JointVector& w) const {
  return 0.5 * w.dot(massMatrix(q) * w);
}

double RigidBodyDynamics::potentialEnergy(const JointVector& q) const {
  const Trig t(q);
  return params_.gravity_m_s2 *
         (k1_ * t.s1 + ky1_ * t.c1 + k2_ * t.s12 + ky2_ * t.c12 + k3_ * t.s123 + ky3_ * t.c123);
}

RigidBodyModel::RigidBodyModel(const RigidBodyParams& params, double period_s, int substeps)
    : dynamics_(params), substep_s_(period_s / substeps), substeps_(substeps) {}

void RigidBodyModel::step(JointState& state, const JointVector& torque_Nm) const {
  for (int i = 0; i < substeps_; ++i) substep(state, torque_Nm);
}

void RigidBodyModel::substep(JointState& state, const JointVector& torque_Nm) const {
  // Classical RK4 on x = (q, w), x' = (w, forwardDynamics(q, w, tau)), tau constant over the substep.
  const double h = substep_s_;
  const JointVector& q = state.position_rad;
  const JointVector& w = state.velocity_rad_s;
  const JointVector a1 = dynamics_.forwardDynamics(q, w, torque_Nm);
  const JointVector q2 = q + 0.5 * h * w, w2 = w + 0.5 * h * a1;
  const JointVector a2 = dynamics_.forwardDynamics(q2, w2, torque_Nm);
  const JointVector q3 = q + 0.5 * h * w2, w3 = w + 0.5 * h * a2;
  const JointVector a3 = dynamics_.forwardDynamics(q3, w3, torque_Nm);
  const JointVector q4 = q + h * w3, w4 = w + h * a3;
  const JointVector a4 = dynamics_.forwardDynamics(q4, w4, torque_Nm);
  state.position_rad = q + (h / 6.0) * (w + 2.0 * w2 + 2.0 * w3 + w4);
  state.velocity_rad_s = w + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
}

JointVector RigidBodyModel::motionBias(const JointVector& q, const JointVector& w) const {
  return dynamics_.coriolis(q, w) + dynamics_.gravity(q);
}

}  // namespace arm
