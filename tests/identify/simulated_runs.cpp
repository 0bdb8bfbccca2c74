#include "simulated_runs.hpp"

#include <cmath>
#include <random>

#include "arm_math/angles.hpp"

namespace arm::test {

namespace {

// Box-Muller on the engine's raw output: the same numbers on every standard library.
class Gaussian {
 public:
  explicit Gaussian(std::uint64_t seed) : engine_(seed) {}
  double operator()(double sigma) {
    const double u1 = (static_cast<double>(engine_() >> 11) + 0.5) * 0x1.0p-53;
    const double u2 = static_cast<double>(engine_() >> 11) * 0x1.0p-53;
    return sigma * std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

 private:
  std::mt19937_64 engine_;
};

}  // namespace

RigidBodyParams unusualArm() {
  RigidBodyParams p;
  p.link_lengths_m = {0.2, 0.2, 0.02};
  p.links[0] = {0.9, 0.085, 4.0e-3, 0.012};
  p.links[1] = {0.6, 0.115, 2.5e-3, -0.016};
  p.links[2] = {0.3, 0.012, 2.0e-5, 0.004};
  p.armature_kg_m2 = JointVector(2.0e-3, 1.5e-3, 1.0e-4);
  p.viscous_Nm_s_rad = JointVector(0.05, 0.03, 0.002);
  p.coulomb_Nm = JointVector(0.04, 0.03, 0.003);
  p.coulomb_smoothing_rad_s = 0.01;
  p.gravity_m_s2 = 9.81;
  return p;
}

FourierTrajectory excitation(std::uint64_t seed, int periods) {
  Gaussian random(seed);
  FourierTrajectory f;
  f.base_frequency_hz = 0.1;
  f.harmonics = 5;
  f.periods = periods;
  f.q_start = JointVector(0.3, -0.6, 0.5);
  for (int j = 0; j < kNumJoints; ++j) {
    for (int l = 1; l <= f.harmonics; ++l) {
      f.a[static_cast<size_t>(j)][static_cast<size_t>(l - 1)] = random.uniform(-0.45, 0.45) / l;
      f.b[static_cast<size_t>(j)][static_cast<size_t>(l - 1)] = random.uniform(-0.45, 0.45) / l;
    }
  }
  f.makeRestAtStart();
  return f;
}

Recording exactRun(const RigidBodyParams& arm, const FourierTrajectory& trajectory, double period_s) {
  const RigidBodyDynamics dynamics(arm);
  const auto ticks = static_cast<int>(std::lround(trajectory.duration_s() / period_s)) + 1;
  Recording r(static_cast<size_t>(ticks));
  for (int k = 0; k < ticks; ++k) {
    RecordedTick& tick = r[static_cast<size_t>(k)];
    tick.t_s = k * period_s;
    const FourierSample s = trajectory.sample(tick.t_s);
    tick.position_rad = s.position_rad;
    tick.velocity_rad_s = s.velocity_rad_s;
    tick.torque_Nm = dynamics.inverseDynamics(s.position_rad, s.velocity_rad_s, s.acceleration_rad_s2);
  }
  return r;
}

Recording simulatedRun(const RigidBodyParams& arm, const FourierTrajectory& trajectory, const MeasurementNoise& noise,
                       double period_s) {
  const RigidBodyModel plant(arm, period_s, 4);
  const RigidBodyDynamics& model = plant.dynamics();
  Gaussian random(noise.seed);
  const double count = kTwoPi / noise.encoder_counts_per_turn;
  const double bandwidth = kTwoPi * 5.0;  // the PD's, in acceleration units
  const auto ticks = static_cast<int>(std::lround(trajectory.duration_s() / period_s)) + 1;
  JointState state;
  state.position_rad = trajectory.q_start;
  JointVector acting = model.inverseDynamics(state.position_rad, state.velocity_rad_s,
                                             trajectory.sample(0.0).acceleration_rad_s2);
  Recording r(static_cast<size_t>(ticks));
  for (int k = 0; k < ticks; ++k) {
    RecordedTick& tick = r[static_cast<size_t>(k)];
    tick.t_s = k * period_s;
    for (int j = 0; j < kNumJoints; ++j) {
      tick.position_rad[j] = std::round(state.position_rad[j] / count) * count;
      tick.velocity_rad_s[j] = state.velocity_rad_s[j] + random(noise.velocity_noise_rad_s);
      tick.torque_Nm[j] = acting[j] + random(noise.torque_noise_Nm[j]);
    }
    const FourierSample d = trajectory.sample(tick.t_s);
    const JointVector a = d.acceleration_rad_s2 + bandwidth * bandwidth * (d.position_rad - tick.position_rad) +
                          2.0 * bandwidth * (d.velocity_rad_s - tick.velocity_rad_s);
    const JointVector command = model.inverseDynamics(tick.position_rad, tick.velocity_rad_s, a);
    plant.step(state, acting);
    acting = command;  // one tick later
  }
  return r;
}

BaseFit baseFitOf(const Recording& run, const RigidBodyParams& shape, const FilterOptions& filter) {
  return fitBaseParameters(stackRegression(filterMotion(run, filter), DynamicsRegressor(shape), filter.decimation));
}

}  // namespace arm::test
