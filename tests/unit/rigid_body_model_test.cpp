// The "rigid_body" model, M(q) q'' + C(q, q') q' + g(q) + f(q') = tau, checked against what any
// mechanical system must satisfy and against an independent recursive Newton-Euler (RNEA) written here:
//   - M(q) symmetric positive definite; dM/dt - 2C skew-symmetric; g the gradient of the potential energy;
//   - the closed form equal to RNEA for random q, w, a and random bodies (COM offsets, inertias, armature,
//     friction); inverse dynamics undoing forward dynamics;
//   - RK4's energy drift shrinking as h^4 (a fourth-order method), and below a bound derived from that;
//   - the lecture's arm (point masses at the link ends) and a payload by the parallel axis theorem.
// Random cases use std::mt19937_64 with the fixed seed kSeed, written into the test's XML properties.
#include "arm_math/rigid_body_model.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "arm_math/angles.hpp"
#include "arm_math/seed_model.hpp"

namespace arm {
namespace {

constexpr std::uint64_t kSeed = 20240611;
constexpr int kSamples = 200;

// The lecture's arm: L = (0.2, 0.2, 0.02) m, M2 = M3 = Mend = 0.5 kg at the ends of links 1, 2 and 3.
RigidBodyParams lecture() { return RigidBodyParams::lectureArm({0.2, 0.2, 0.02}, 0.5, 0.5, 0.5, 9.81); }

// A random arm: every term of the model non-zero. The centre of mass may lie a little behind the joint or
// beyond the link's end; each link keeps some inertia so that M stays positive definite.
RigidBodyParams randomArm(std::mt19937_64& rng, bool with_friction) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  RigidBodyParams p;
  for (int i = 0; i < kNumJoints; ++i) {
    const double length = 0.05 + 0.45 * unit(rng);
    p.link_lengths_m[static_cast<size_t>(i)] = length;
    RigidLink& link = p.links[static_cast<size_t>(i)];
    link.mass_kg = 0.1 + 1.9 * unit(rng);
    link.com_m = length * (-0.2 + 1.4 * unit(rng));
    link.inertia_kg_m2 = link.mass_kg * length * length * (0.01 + 0.1 * unit(rng));
    p.armature_kg_m2[i] = 0.01 * unit(rng);
    if (with_friction) {
      p.viscous_Nm_s_rad[i] = 0.5 * unit(rng);
      p.coulomb_Nm[i] = 0.3 * unit(rng);
    }
  }
  p.coulomb_smoothing_rad_s = 0.01 + 0.1 * unit(rng);
  p.gravity_m_s2 = 9.81;
  return p;
}

// The lecture's arm with friction and armature; then random arms with and without friction.
std::vector<RigidBodyParams> parameterSets(std::mt19937_64& rng) {
  std::vector<RigidBodyParams> sets{lecture()};
  RigidBodyParams rubbing = lecture();
  rubbing.viscous_Nm_s_rad = {0.032, 0.032, 0.00032};
  rubbing.coulomb_Nm = {0.02, 0.02, 0.0005};
  rubbing.armature_kg_m2 = {0.001, 0.0005, 0.0001};
  sets.push_back(rubbing);
  for (int i = 0; i < 4; ++i) sets.push_back(randomArm(rng, i % 2 == 0));
  return sets;
}

JointVector randomVector(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> d(-scale, scale);
  return {d(rng), d(rng), d(rng)};
}

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Recursive Newton-Euler for the planar chain, independent of the closed form: link i's absolute angle is
// q1 + ... + qi, its COM lies com_i along it from joint i, and joint i + 1 sits length_i along it.
// Forward pass: each link's angular velocity and acceleration, the linear acceleration of each joint and COM.
// Backward pass: the force f_i and moment n_i that link i - 1 applies to link i at joint i,
//   f_i = m_i (a_ci - g_vec) + f_(i+1),
//   n_i = I_i alpha_i + n_(i+1) + (com_i u_i) x m_i (a_ci - g_vec) + (length_i u_i) x f_(i+1),
// with g_vec = (0, -g). The joint torque is n_i plus the rotor's armature_i a_i and the joint's friction.
JointVector rnea(const RigidBodyParams& p, const JointVector& q, const JointVector& w, const JointVector& a) {
  const Eigen::Vector2d gravity_vec(0.0, -p.gravity_m_s2);
  std::array<Eigen::Vector2d, kNumJoints> u, force;  // link direction; m (a_c - g_vec)
  std::array<double, kNumJoints> alpha{};
  double theta = 0.0, omega = 0.0, angular_acc = 0.0;
  Eigen::Vector2d joint_acc = Eigen::Vector2d::Zero();  // the base does not move
  for (size_t i = 0; i < kNumJoints; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    theta += q[k];
    omega += w[k];
    angular_acc += a[k];
    u[i] = {std::cos(theta), std::sin(theta)};
    const Eigen::Vector2d normal(-u[i].y(), u[i].x());
    // A point r along the link accelerates as the joint plus alpha x (r u) + omega x (omega x r u).
    const Eigen::Vector2d along = angular_acc * normal - omega * omega * u[i];
    const Eigen::Vector2d com_acc = joint_acc + p.links[i].com_m * along;
    force[i] = p.links[i].mass_kg * (com_acc - gravity_vec);
    alpha[i] = angular_acc;
    joint_acc += p.link_lengths_m[i] * along;
  }
  JointVector tau;
  Eigen::Vector2d f_next = Eigen::Vector2d::Zero();
  double n_next = 0.0;
  for (int i = kNumJoints - 1; i >= 0; --i) {
    const auto s = static_cast<size_t>(i);
    const double n = p.links[s].inertia_kg_m2 * alpha[s] + n_next + cross2(p.links[s].com_m * u[s], force[s]) +
                     cross2(p.link_lengths_m[s] * u[s], f_next);
    f_next = force[s] + f_next;
    n_next = n;
    tau[i] = n + p.armature_kg_m2[i] * a[i] + p.viscous_Nm_s_rad[i] * w[i] +
             p.coulomb_Nm[i] * std::tanh(w[i] / p.coulomb_smoothing_rad_s);
  }
  return tau;
}

// dM/dt along w by central differences of massMatrix alone: (M(q + e w) - M(q - e w)) / 2e.
JointMatrix massMatrixRateByDifferences(const RigidBodyDynamics& d, const JointVector& q, const JointVector& w) {
  constexpr double e = 1e-5;
  return (d.massMatrix(q + e * w) - d.massMatrix(q - e * w)) / (2.0 * e);
}

double totalEnergy(const RigidBodyDynamics& d, const JointState& s) {
  return d.kineticEnergy(s.position_rad, s.velocity_rad_s) + d.potentialEnergy(s.position_rad);
}

class RigidBody : public ::testing::Test {
 protected:
  void SetUp() override { RecordProperty("seed", std::to_string(kSeed)); }
  std::mt19937_64 rng_{kSeed};
};

// ---------------------------------------------------------------------------------------------
// The lecture's numbers.

TEST_F(RigidBody, LectureArmHandComputed) {
  const RigidBodyDynamics d(lecture());
  const JointMatrix m = d.massMatrix(JointVector::Zero());
  // M33 = Mend L3^2 = 0.5 * 0.02^2 = 0.0002 kg m^2 (DESIGN.md "The physical arm").
  EXPECT_NEAR(m(2, 2), 0.0002, 1e-17);
  // M11 at q = 0 is the inertia of the stretched arm about joint 1: sum m r^2 =
  // 0.5 * 0.2^2 + 0.5 * 0.4^2 + 0.5 * 0.42^2 = 0.02 + 0.08 + 0.0882 = 0.1882.
  EXPECT_NEAR(m(0, 0), 0.1882, 1e-15);
  // M22 = 0.5 * 0.2^2 + 0.5 * 0.22^2 = 0.0442. Off the diagonal, stretched out, M_ij sums over the bodies
  // outside joint j the mass times its distances from joints i and j: M12 = 0.5 * 0.4 * 0.2 + 0.5 * 0.42 * 0.22.
  EXPECT_NEAR(m(1, 1), 0.0442, 1e-15);
  EXPECT_NEAR(m(0, 1), 0.5 * 0.4 * 0.2 + 0.5 * 0.42 * 0.22, 1e-15);
  EXPECT_NEAR(m(0, 2), 0.5 * 0.42 * 0.02, 1e-15);
  EXPECT_NEAR(m(1, 2), 0.5 * 0.22 * 0.02, 1e-15);
  // Gravity at q = 0 (stretched horizontally): g3 = 0.5 * 9.81 * 0.02 = 0.0981 N m,
  // g1 = 9.81 * 0.5 * (0.2 + 0.4 + 0.42) = 5.0031 N m.
  const JointVector g = d.gravity(JointVector::Zero());
  EXPECT_NEAR(g[2], 0.0981, 1e-15);
  EXPECT_NEAR(g[1], 9.81 * 0.5 * (0.2 + 0.22), 1e-14);
  EXPECT_NEAR(g[0], 5.0031, 1e-14);
}

// ---------------------------------------------------------------------------------------------
// Structure of M, C and g.

TEST_F(RigidBody, MassMatrixIsSymmetricPositiveDefinite) {
  for (const RigidBodyParams& p : parameterSets(rng_)) {
    const RigidBodyDynamics d(p);
    for (int i = 0; i < kSamples; ++i) {
      const JointVector q = randomVector(rng_, kPi);
      const JointMatrix m = d.massMatrix(q);
      ASSERT_EQ((m - m.transpose()).norm(), 0.0) << "sample " << i;
      const Eigen::SelfAdjointEigenSolver<JointMatrix> eig(m);
      ASSERT_GT(eig.eigenvalues().minCoeff(), 0.0) << "sample " << i << " q " << q.transpose();
    }
  }
}

TEST_F(RigidBody, MassMatrixDerivativeMatchesFiniteDifferences) {
  constexpr double e = 1e-5;
  for (const RigidBodyParams& p : parameterSets(rng_)) {
    const RigidBodyDynamics d(p);
    for (int i = 0; i < kSamples; ++i) {
      const JointVector q = randomVector(rng_, kPi);
      const double scale = d.massMatrix(q).norm();
      for (int k = 0; k < kNumJoints; ++k) {
        const JointVector dq = e * JointVector::Unit(k);
        const JointMatrix fd = (d.massMatrix(q + dq) - d.massMatrix(q - dq)) / (2.0 * e);
        // Central differences: truncation e^2 |M'''| / 6 ~ 1e-11 scale, rounding 1e-16 / e ~ 1e-11 scale.
        ASSERT_LT((d.massMatrixDerivative(q, k) - fd).norm(), 1e-8 * scale) << "sample " << i << " k " << k;
      }
      ASSERT_EQ(d.massMatrixDerivative(q, 0).norm(), 0.0);  // M does not depend on q1
    }
  }
}

TEST_F(RigidBody, MassMatrixRateMinusTwoCoriolisIsSkewSymmetric) {
  for (const RigidBodyParams& p : parameterSets(rng_)) {
    const RigidBodyDynamics d(p);
    for (int i = 0; i < kSamples; ++i) {
      const JointVector q = randomVector(rng_, kPi);
      const JointVector w = randomVector(rng_, 5.0);
      const JointMatrix n = massMatrixRateByDifferences(d, q, w) - 2.0 * d.coriolisMatrix(q, w);
      const double scale = d.massMatrix(q).norm() * w.norm();
      ASSERT_LT((n + n.transpose()).norm(), 1e-8 * scale) << "sample " << i;
      // Hence x' (dM/dt - 2C) x = 0 for every x: the power balance d/dt (1/2 w' M w) = w' (tau - g - f).
      const JointVector x = randomVector(rng_, 1.0);
      ASSERT_LT(std::abs(x.dot(n * x)), 1e-8 * scale) << "sample " << i;
    }
  }
}

TEST_F(RigidBody, CoriolisVectorIsTheCoriolisMatrixTimesTheVelocity) {
  for (const RigidBodyParams& p : parameterSets(rng_)) {
    const RigidBodyDynamics d(p);
    for (int i = 0; i < kSamples; ++i) {
      const JointVector q = randomVector(rng_, kPi);
      const JointVector w = randomVector(rng_, 5.0);
      const JointMatrix c = d.coriolisMatrix(q, w);
      // Relative to the size of the terms summed: |C| |w|.
      ASSERT_LE((d.coriolis(q, w) - c * w).norm(), 1e-12 * c.norm() * w.norm()) << "sample " << i;
    }
  }
}

TEST_F(RigidBody, GravityIsTheGradientOfThePotentialEnergy) {
  constexpr double e = 1e-5;
  for (const RigidBodyParams& p : parameterSets(rng_)) {
    const RigidBodyDynamics d(p);
    const double scale = p.gravity_m_s2 * (p.links[0].mass_kg + p.links[1].mass_kg + p.links[2].mass_kg) *
                         (p.link_lengths_m[0] + p.link_lengths_m[1] + p.link_lengths_m[2]);
    for (int i = 0; i < kSamples; ++i) {
      const JointVector q = randomVector(rng_, kPi);
      const JointVector g = d.gravity(q);
      for (int k = 0; k < kNumJoints; ++k) {
        const JointVector dq = e * JointVector::Unit(k);
        const double fd = (d.potentialEnergy(q + dq) - d.potentialEnergy(q - dq)) / (2.0 * e);
        ASSERT_NEAR(g[k], fd, 1e-9 * scale) << "sample " << i << " joint " << k;
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The closed form against the independent Newton-Euler recursion.

TEST_F(RigidBody, InverseDynamicsAgreesWithRecursiveNewtonEuler) {
  for (const RigidBodyParams& p : parameterSets(rng_)) {
    const RigidBodyDynamics d(p);
    for (int i = 0; i < kSamples; ++i) {
      const JointVector q = randomVector(rng_, kPi);
      const JointVector w = randomVector(rng_, 5.0);
      const JointVector a = randomVector(rng_, 50.0);
      const JointVector closed = d.inverseDynamics(q, w, a);
      const JointVector recursive = rnea(p, q, w, a);
      // Relative to the largest of the terms that sum to tau.
      const double scale = std::max({(d.massMatrix(q) * a).norm(), d.coriolis(q, w).norm(), d.gravity(q).norm(),
                                     d.friction(w).norm()});
      ASSERT_LE((closed - recursive).norm(), 1e-12 * scale)
          << "sample " << i << "\n q " << q.transpose() << "\n w " << w.transpose() << "\n a " << a.transpose()
          << "\n closed form " << closed.transpose() << "\n RNEA        " << recursive.transpose();
    }
  }
}

TEST_F(RigidBody, EachTermAgreesWithRecursiveNewtonEuler) {
  // RNEA with w = 0, a = 0 is g(q); with a = 0 and no gravity, C(q, w) w; with unit a, the columns of M.
  for (RigidBodyParams p : parameterSets(rng_)) {
    p.viscous_Nm_s_rad.setZero();
    p.coulomb_Nm.setZero();
    const RigidBodyDynamics d(p);
    RigidBodyParams weightless = p;
    weightless.gravity_m_s2 = 0.0;
    for (int i = 0; i < kSamples; ++i) {
      const JointVector q = randomVector(rng_, kPi);
      const JointVector w = randomVector(rng_, 5.0);
      const JointVector g = d.gravity(q);
      ASSERT_LE((g - rnea(p, q, JointVector::Zero(), JointVector::Zero())).norm(), 1e-13 * g.norm() + 1e-300);
      const JointVector c = d.coriolis(q, w);
      const double c_scale = d.massMatrix(q).norm() * w.squaredNorm();
      ASSERT_LE((c - rnea(weightless, q, w, JointVector::Zero())).norm(), 1e-13 * c_scale) << "sample " << i;
      const JointMatrix m = d.massMatrix(q);
      for (int k = 0; k < kNumJoints; ++k) {
        const JointVector column = rnea(weightless, q, JointVector::Zero(), JointVector::Unit(k));
        ASSERT_LE((m.col(k) - column).norm(), 1e-13 * m.norm()) << "sample " << i << " column " << k;
      }
    }
  }
}

TEST_F(RigidBody, InverseDynamicsUndoesForwardDynamics) {
  for (const RigidBodyParams& p : parameterSets(rng_)) {
    const RigidBodyDynamics d(p);
    for (int i = 0; i < kSamples; ++i) {
      const JointVector q = randomVector(rng_, kPi);
      const JointVector w = randomVector(rng_, 5.0);
      const JointVector tau = randomVector(rng_, 5.0);
      const JointVector a = d.forwardDynamics(q, w, tau);
      // The round trip loses what the solve loses: cond(M) times the rounding of the terms.
      const JointMatrix m = d.massMatrix(q);
      const double cond = m.norm() * m.inverse().norm();
      const double scale = tau.norm() + d.coriolis(q, w).norm() + d.gravity(q).norm() + d.friction(w).norm();
      ASSERT_LE((d.inverseDynamics(q, w, a) - tau).norm(), 1e-14 * cond * scale) << "sample " << i;
    }
  }
}

TEST_F(RigidBody, ModelBiasIsCoriolisGravityAndFriction) {
  for (const RigidBodyParams& p : parameterSets(rng_)) {
    const RigidBodyModel model(p, 0.001, 4);
    const RigidBodyDynamics& d = model.dynamics();
    for (int i = 0; i < kSamples; ++i) {
      const JointVector q = randomVector(rng_, kPi);
      const JointVector w = randomVector(rng_, 5.0);
      const JointVector a = randomVector(rng_, 50.0);
      ASSERT_EQ(model.massMatrix(q), d.massMatrix(q));
      const JointVector tau = model.massMatrix(q) * a + model.bias(q, w);
      ASSERT_LE((tau - d.inverseDynamics(q, w, a)).norm(), 1e-14 * (1.0 + tau.norm())) << "sample " << i;
    }
  }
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
      moment_kg_m += p.links[i].mass_kg * (reach_m + std::abs(p.links[i].com_m));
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

// ---------------------------------------------------------------------------------------------
// Payload.

TEST_F(RigidBody, PayloadAtTheEndOfPointMassesIsAHeavierEndMass) {
  const RigidBodyDynamics loaded(lecture().withPayload(0.2));
  const RigidBodyDynamics heavier(RigidBodyParams::lectureArm({0.2, 0.2, 0.02}, 0.5, 0.5, 0.7, 9.81));
  EXPECT_NEAR(loaded.params().links[2].mass_kg, 0.7, 1e-15);
  EXPECT_NEAR(loaded.params().links[2].com_m, 0.02, 1e-17);
  EXPECT_NEAR(loaded.params().links[2].inertia_kg_m2, 0.0, 1e-20);
  for (int i = 0; i < kSamples; ++i) {
    const JointVector q = randomVector(rng_, kPi);
    const JointVector w = randomVector(rng_, 5.0);
    ASSERT_LE((loaded.massMatrix(q) - heavier.massMatrix(q)).norm(), 1e-15) << "sample " << i;
    ASSERT_LE((loaded.gravity(q) - heavier.gravity(q)).norm(), 1e-14) << "sample " << i;
    ASSERT_LE((loaded.coriolis(q, w) - heavier.coriolis(q, w)).norm(), 1e-14) << "sample " << i;
  }
  const RigidBodyParams none = lecture().withPayload(0.0);
  EXPECT_EQ(none.links[2].mass_kg, 0.5);
  EXPECT_EQ(none.links[2].com_m, 0.02);
}

// A payload p at the tip of a link whose own COM is not at its end: the combined body has mass m + p,
// COM c = (m r + p L) / (m + p) and inertia I + m (r - c)^2 + p (L - c)^2 about c. Checked two ways: the
// inertia about the joint, I + m r^2 + p L^2 = I' + (m + p) c^2; and the whole arm's M and g, which must gain
// exactly a point mass's p J' J and J' (0, p g), with J the tip's linear-velocity Jacobian.
TEST_F(RigidBody, PayloadOnABodyFollowsTheParallelAxisTheorem) {
  RigidBodyParams p = lecture();
  p.link_lengths_m = {0.3, 0.25, 0.1};
  p.links = {RigidLink{1.0, 0.14, 0.006}, RigidLink{0.7, 0.1, 0.004}, RigidLink{0.4, 0.035, 0.0007}};
  constexpr double kPayload_kg = 0.3;
  const RigidBodyParams loaded = p.withPayload(kPayload_kg);
  const RigidLink& before = p.links[2];
  const RigidLink& after = loaded.links[2];
  const double length = p.link_lengths_m[2];
  EXPECT_NEAR(after.mass_kg, 0.7, 1e-15);
  EXPECT_NEAR(after.com_m, (0.4 * 0.035 + 0.3 * 0.1) / 0.7, 1e-15);
  EXPECT_NEAR(after.inertia_kg_m2 + after.mass_kg * after.com_m * after.com_m,
              before.inertia_kg_m2 + before.mass_kg * before.com_m * before.com_m + kPayload_kg * length * length,
              1e-15);
  EXPECT_EQ(loaded.links[0].mass_kg, p.links[0].mass_kg);
  EXPECT_EQ(loaded.links[1].com_m, p.links[1].com_m);

  const RigidBodyDynamics arm(p), with(loaded);
  for (int i = 0; i < kSamples; ++i) {
    const JointVector q = randomVector(rng_, kPi);
    const double t1 = q[0], t12 = q[0] + q[1], t123 = q[0] + q[1] + q[2];
    const auto& l = p.link_lengths_m;
    // The tip (x, y) = sum l_i (cos, sin) of the absolute angles; J = d(x, y)/dq.
    Eigen::Matrix<double, 2, kNumJoints> jac;
    jac << -l[0] * std::sin(t1) - l[1] * std::sin(t12) - l[2] * std::sin(t123),
        -l[1] * std::sin(t12) - l[2] * std::sin(t123), -l[2] * std::sin(t123),
        l[0] * std::cos(t1) + l[1] * std::cos(t12) + l[2] * std::cos(t123), l[1] * std::cos(t12) + l[2] * std::cos(t123),
        l[2] * std::cos(t123);
    const JointMatrix expected_m = arm.massMatrix(q) + kPayload_kg * jac.transpose() * jac;
    ASSERT_LE((with.massMatrix(q) - expected_m).norm(), 1e-14) << "sample " << i;
    const JointVector expected_g = arm.gravity(q) + jac.transpose() * Eigen::Vector2d(0.0, kPayload_kg * 9.81);
    ASSERT_LE((with.gravity(q) - expected_g).norm(), 1e-13) << "sample " << i;
  }
}

// ---------------------------------------------------------------------------------------------
// The seed model read as M a + bias.

TEST(SeedModelAsDynamics, MassMatrixAndBiasReproduceItsOwnStep) {
  std::mt19937_64 rng(kSeed);
  const SeedModel model{SeedModelConfig{}};
  for (int i = 0; i < kSamples; ++i) {
    const JointVector q = randomVector(rng, kPi);
    const JointVector w = randomVector(rng, 5.0);
    const JointVector tau = randomVector(rng, 2.0);
    JointState s{q, w};
    model.step(s, tau);
    const JointVector expected = w + 0.001 * model.massMatrix(q).inverse() * (tau - model.bias(q, w));
    for (int k = 0; k < kNumJoints; ++k) {
      ASSERT_NEAR(s.velocity_rad_s[k], expected[k], 1e-15) << "sample " << i << " joint " << k;
      ASSERT_NEAR(s.position_rad[k], q[k] + 0.001 * w[k], 1e-15) << "sample " << i << " joint " << k;
    }
  }
  // M = diag(M_i L_i) with M = (1.5, 1.0, 0.5), L = (0.2, 0.2, 0.02).
  const JointMatrix m = model.massMatrix(JointVector::Zero());
  EXPECT_NEAR(m(0, 0), 0.3, 1e-16);
  EXPECT_NEAR(m(1, 1), 0.2, 1e-16);
  EXPECT_NEAR(m(2, 2), 0.01, 1e-17);
  EXPECT_EQ(m(0, 1), 0.0);
}

}  // namespace
}  // namespace arm
