#pragma once
// What the tests of the "rigid_body" model, M(q) q'' + C(q, q') q' + g(q) + f(q') = tau, share: the lecture's arm,
// random arms and states, and a fixture that records its seed. Random cases use std::mt19937_64 with the fixed
// seed kSeed, written into the test's XML properties.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "arm_math/rigid_body_model.hpp"

namespace arm {

constexpr std::uint64_t kSeed = 20240611;
constexpr int kSamples = 200;

// The lecture's arm: L = (0.2, 0.2, 0.02) m, M2 = M3 = Mend = 0.5 kg at the ends of links 1, 2 and 3.
inline RigidBodyParams lecture() { return RigidBodyParams::lectureArm({0.2, 0.2, 0.02}, 0.5, 0.5, 0.5, 9.81); }

// A random arm: every term of the model non-zero. The centre of mass may lie a little behind the joint or
// beyond the link's end, and off the link's axis; each link keeps some inertia so that M stays positive definite.
inline RigidBodyParams randomArm(std::mt19937_64& rng, bool with_friction) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  RigidBodyParams p;
  for (int i = 0; i < kNumJoints; ++i) {
    const double length = 0.05 + 0.45 * unit(rng);
    p.link_lengths_m[static_cast<size_t>(i)] = length;
    RigidLink& link = p.links[static_cast<size_t>(i)];
    link.mass_kg = 0.1 + 1.9 * unit(rng);
    link.com_m = length * (-0.2 + 1.4 * unit(rng));
    link.com_y_m = length * (-0.3 + 0.6 * unit(rng));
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
inline std::vector<RigidBodyParams> parameterSets(std::mt19937_64& rng) {
  std::vector<RigidBodyParams> sets{lecture()};
  RigidBodyParams rubbing = lecture();
  rubbing.viscous_Nm_s_rad = {0.032, 0.032, 0.00032};
  rubbing.coulomb_Nm = {0.02, 0.02, 0.0005};
  rubbing.armature_kg_m2 = {0.001, 0.0005, 0.0001};
  sets.push_back(rubbing);
  for (int i = 0; i < 4; ++i) sets.push_back(randomArm(rng, i % 2 == 0));
  return sets;
}

inline JointVector randomVector(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> d(-scale, scale);
  return {d(rng), d(rng), d(rng)};
}

class RigidBody : public ::testing::Test {
 protected:
  void SetUp() override { RecordProperty("seed", std::to_string(kSeed)); }
  std::mt19937_64 rng_{kSeed};
};

}  // namespace arm
