#pragma once
// "rigid_body": the planar 3R chain as a physical arm, M(q) q'' + C(q, q') q' + g(q) + f(q') = tau.
// Relative joint angles and gravity along -y of the base frame, as in the kinematics. Each link carries
// one rigid body (mass, centre of mass in the link's plane, inertia about the centre of mass); each joint has
// the rotor inertia reflected through its gear (armature), viscous and Coulomb friction.
// Every term is in closed form; nothing allocates. The lecture's arm is the case of point masses at the
// link ends (RigidBodyParams::lectureArm).
#include <array>

#include "arm_math/dynamics_model.hpp"

namespace arm {

struct RigidLink {
  double mass_kg = 0.5;
  double com_m = 0.2;               // centre of mass along the link (x), from the joint that drives it
  double inertia_kg_m2 = 0.0;       // about the centre of mass, normal to the plane
  double com_y_m = 0.0;             // centre of mass across the link (y, 90 degrees ahead of x)
};

struct RigidBodyParams {
  std::array<double, kNumJoints> link_lengths_m{0.2, 0.2, 0.02};
  std::array<RigidLink, kNumJoints> links{RigidLink{0.5, 0.2, 0.0}, RigidLink{0.5, 0.2, 0.0},
                                          RigidLink{0.5, 0.02, 0.0}};
  JointVector armature_kg_m2 = JointVector::Zero();    // rotor inertia times the gear ratio squared
  JointVector viscous_Nm_s_rad = JointVector::Zero();  // friction torque per joint speed
  JointVector coulomb_Nm = JointVector::Zero();        // friction torque at any speed
  // Coulomb friction is tanh(w / this): smooth, so that the integrator sees no jump at w = 0.
  double coulomb_smoothing_rad_s = 0.01;
  double gravity_m_s2 = 9.81;

  // Point masses M2, M3 and Mend at the ends of links 1, 2 and 3: the lecture's arm.
  static RigidBodyParams lectureArm(const std::array<double, kNumJoints>& link_lengths_m, double m2_kg, double m3_kg,
                                    double m_end_kg, double gravity_m_s2);
  // The same arm carrying an extra point mass at the end of link 3 (a payload the controller may not know).
  RigidBodyParams withPayload(double payload_kg) const;
};

// The terms of the equation of motion, each in closed form.
class RigidBodyDynamics {
 public:
  explicit RigidBodyDynamics(const RigidBodyParams& params);

  JointMatrix massMatrix(const JointVector& q) const;  // armature included on the diagonal
  // dM/dq_k, k = 1 (q2) or 2 (q3); M does not depend on q1.
  JointMatrix massMatrixDerivative(const JointVector& q, int k) const;
  // C(q, w) from the Christoffel symbols of M, so that dM/dt - 2C is skew-symmetric.
  JointMatrix coriolisMatrix(const JointVector& q, const JointVector& w) const;
  JointVector coriolis(const JointVector& q, const JointVector& w) const;  // C(q, w) w
  JointVector gravity(const JointVector& q) const;   // dV/dq: the torques that hold the arm still
  JointVector friction(const JointVector& w) const;  // viscous plus smoothed Coulomb
  // M^-1 (tau - C w - g - f).
  JointVector forwardDynamics(const JointVector& q, const JointVector& w, const JointVector& torque_Nm) const;
  // M a + C w + g + f.
  JointVector inverseDynamics(const JointVector& q, const JointVector& w, const JointVector& acceleration) const;

  double kineticEnergy(const JointVector& q, const JointVector& w) const;  // 1/2 w' M w
  double potentialEnergy(const JointVector& q) const;                     // sum of m g y_com
  const RigidBodyParams& params() const { return params_; }

 private:
  // The sines and cosines every term needs, from three sincos and the angle-sum identities: computed once
  // per evaluation, they are most of what forward dynamics costs.
  struct Trig {
    double c1, s1, c12, s12, c123, s123;  // absolute link angles
    double c2, s2, c3, s3, c23, s23;      // relative ones
    explicit Trig(const JointVector& q);
  };
  JointMatrix massMatrix(const Trig& t) const;
  JointVector coriolis(const Trig& t, const JointVector& w) const;
  JointVector gravity(const Trig& t) const;

  RigidBodyParams params_;
  // With e12 = b12 c2 - d12 s2, e13 = b13 c23 - d13 s23, e23 = b23 c3 - d23 s3 (the d terms from centres of mass
  // off the link's axis): M11 = a1 + 2 (e12 + e13 + e23), M12 = a2 + e12 + e13 + 2 e23, and so on.
  double a1_ = 0.0, a2_ = 0.0, a3_ = 0.0;
  double b12_ = 0.0, b13_ = 0.0, b23_ = 0.0;
  double d12_ = 0.0, d13_ = 0.0, d23_ = 0.0;
  // Link k's first moment about its joint, the links beyond it counted at its end: along (kx) and across (ky).
  // gravity: G_k = kx_k cos(theta_k) - ky_k sin(theta_k); g1 = g (G1 + G2 + G3), g2 = g (G2 + G3), g3 = g G3.
  double k1_ = 0.0, k2_ = 0.0, k3_ = 0.0;
  double ky1_ = 0.0, ky2_ = 0.0, ky3_ = 0.0;
};

// The integrator of RigidBodyModel, named so: the classical fourth-order Runge-Kutta method.
enum class RigidBodyIntegrator { RungeKutta4 };

class RigidBodyModel final : public DynamicsModel {
 public:
  // One period of period_s is integrated in `substeps` classical RK4 steps.
  RigidBodyModel(const RigidBodyParams& params, double period_s, int substeps);

  const char* name() const override { return "rigid_body"; }
  void step(JointState& state, const JointVector& torque_Nm) const override;
  int substeps() const override { return substeps_; }
  void substep(JointState& state, const JointVector& torque_Nm) const override;
  JointMatrix massMatrix(const JointVector& q) const override { return dynamics_.massMatrix(q); }
  JointVector motionBias(const JointVector& q, const JointVector& w) const override;
  JointVector friction(const JointVector& w) const override { return dynamics_.friction(w); }

  const RigidBodyDynamics& dynamics() const { return dynamics_; }

 private:
  RigidBodyDynamics dynamics_;
  double substep_s_;
  int substeps_;
};

}  // namespace arm
