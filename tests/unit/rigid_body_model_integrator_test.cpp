// The "rigid_body" model stepped by RK4: tau = g(q) holds the arm still, and the energy drift shrinks as h^4 (a
// fourth-order method) and stays below a bound derived from that.
#include "arm_math/rigid_body_model.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <vector>

#include "arm_math/angles.hpp"
#include "rigid_body_model_test_support.hpp"

namespace arm {
namespace {

double totalEnergy(const RigidBodyDynamics& d, const JointState& s) {
  return d.kineticEnergy(s.position_rad, s.velocity_rad_s) + d.potentialEnergy(s.position_rad);
}

// ---------------------------------------------------------------------------------------------
// Holding still, and the integrator.

TEST_F(RigidBody, GravityTorqueHoldsTheArmStill) {
  for (const RigidBodyParams& p : parameterSets(rng_)) {
    const RigidBodyModel model(p, 0.001, 4);
    for (int i = 0; i < 5; ++i) {
      const JointVector q = randomVector(rng_, kPi);
      const JointVector tau = model.dynamics().gravity(q);
      EXPECT_LE(model.dynamics().forwardDynamics(q, JointVector::Zero(), tau).norm(), 1e-12);
      JointState state{q, JointVector::Zero()};
      for (int k = 0; k < 1000; ++k) model.step(state, tau);  // 1 s at 1 kHz
      EXPECT_LE((state.position_rad - q).norm(), 1e-9) << "pose " << i;
      EXPECT_LE(state.velocity_rad_s.norm(), 1e-9) << "pose " << i;
    }
  }
}

// The largest rate of the motion at a state: the fastest link's angular speed, and the fastest
// small-oscillation frequency sqrt(|eig(M^-1 dg/dq)|) about the pose. The solution's k-th time derivative
// is of order Lambda^k times its size.
double motionRate(const RigidBodyDynamics& d, const JointState& s) {
  const JointVector& q = s.position_rad;
  const JointVector& w = s.velocity_rad_s;
  constexpr double e = 1e-6;
  JointMatrix stiffness;
  for (int k = 0; k < kNumJoints; ++k) {
    const JointVector dq = e * JointVector::Unit(k);
    stiffness.col(k) = (d.gravity(q + dq) - d.gravity(q - dq)) / (2.0 * e);
  }
  const Eigen::EigenSolver<JointMatrix> eig(d.massMatrix(q).inverse() * stiffness, false);
  const double oscillation = std::sqrt(eig.eigenvalues().cwiseAbs().maxCoeff());
  const double link_speed = std::max({std::abs(w[0]), std::abs(w[0] + w[1]), std::abs(w[0] + w[1] + w[2])});
  return std::max(oscillation, link_speed);
}

struct Drift {
  double energy_J = 0.0;  // max over time of |E(t) - E(0)|
  double rate = 0.0;      // max over time of motionRate
};

Drift energyDrift(const RigidBodyParams& p, const JointVector& q0, double h, double duration_s) {
  const RigidBodyModel model(p, h, 1);  // one RK4 step of h per call
  JointState s{q0, JointVector::Zero()};
  const double e0 = totalEnergy(model.dynamics(), s);
  Drift drift;
  const int steps = static_cast<int>(std::lround(duration_s / h));
  for (int k = 0; k < steps; ++k) {
    model.substep(s, JointVector::Zero());
    drift.energy_J = std::max(drift.energy_J, std::abs(totalEnergy(model.dynamics(), s) - e0));
    drift.rate = std::max(drift.rate, motionRate(model.dynamics(), s));
  }
  return drift;
}

// Energy conservation under RK4 without friction or torque, released from rest into gravity (a chaotic
// triple pendulum, so only 1.5 s).
//
// The bound. The exact flow keeps E, so the drift is the sum over the steps of each step's own energy error,
// E(x_(n+1)) - E(x_n). Classical RK4 has local error O(h^5): one step's error is h^5 times a combination of the
// solution's fifth derivatives, so for a motion of rate Lambda (motionRate above; the k-th derivative is of order
// Lambda^k times the state) one step changes E by at most about c (Lambda h)^5 E_scale, with E_scale the
// energy's range (2 g sum m_i times the height of COM i at most) and c of order RK4's error constant 1/120.
// Over T / h steps the drift is at most
//   |dE| <= (T / h) c (Lambda h)^5 E_scale = c T Lambda^5 h^4 E_scale,
// fourth order in h: halving h divides it by 2^4 = 16 (by 32 for a harmonic oscillator, whose h^5 energy term
// vanishes). So the test asserts (1) the ratio of the drifts at 2h and h, and at h and h/2, exceeds 10, and
// (2) the drift at the plant's own substep h = 1 ms / 4 is below T Lambda^5 h^4 E_scale / 120, Lambda the
// largest motionRate along the run. Measured (seed-independent; fixed poses): ratios 15.1 to 17.1, and the
// drift 18 to 700 times below that bound, e.g. 1.7e-7 J of 10 J over 1.5 s for the lecture's arm, whose light
// wrist whips round at up to 200 rad/s.
TEST_F(RigidBody, EnergyDriftOfRungeKuttaIsFourthOrderAndBounded) {
  RigidBodyParams bodies = lecture();
  bodies.links = {RigidLink{0.8, 0.12, 0.003}, RigidLink{0.5, 0.09, 0.002}, RigidLink{0.3, 0.05, 0.0004}};
  bodies.armature_kg_m2 = {0.002, 0.001, 0.0005};
  const std::vector<RigidBodyParams> arms{lecture(), bodies};
  const std::vector<JointVector> poses{{0.3, 0.2, -0.4}, {1.2, -0.5, 0.9}, {-0.7, 1.0, 0.0}};
  constexpr double kDuration_s = 1.5;
  constexpr double kPlantSubstep_s = 0.001 / 4;
  for (size_t a = 0; a < arms.size(); ++a) {
    const RigidBodyParams& p = arms[a];
    // Body i's COM is at most sum_(j<i) l_j + |r_i| above or below the base: V spans 2 g sum m_i that.
    double moment_kg_m = 0.0, reach_m = 0.0;
    for (size_t i = 0; i < kNumJoints; ++i) {
      moment_kg_m += p.links[i].mass_kg * (reach_m + std::hypot(p.links[i].com_m, p.links[i].com_y_m));
      reach_m += p.link_lengths_m[i];
    }
    const double energy_scale_J = 2.0 * p.gravity_m_s2 * moment_kg_m;
    for (const JointVector& q0 : poses) {
      const Drift coarse = energyDrift(p, q0, 2.0 * kPlantSubstep_s, kDuration_s);
      const Drift fine = energyDrift(p, q0, kPlantSubstep_s, kDuration_s);
      const Drift finer = energyDrift(p, q0, 0.5 * kPlantSubstep_s, kDuration_s);
      const double bound =
          kDuration_s * std::pow(fine.rate, 5) * std::pow(kPlantSubstep_s, 4) * energy_scale_J / 120.0;
      EXPECT_GT(coarse.energy_J / fine.energy_J, 10.0) << "arm " << a << " pose " << q0.transpose();
      EXPECT_GT(fine.energy_J / finer.energy_J, 10.0) << "arm " << a << " pose " << q0.transpose();
      EXPECT_LT(fine.energy_J, bound) << "arm " << a << " pose " << q0.transpose();
    }
  }
}

}  // namespace
}  // namespace arm
