// Google Benchmark of the estimation (arm_identify) on a 60 s recording at 1 kHz: the filtering and stacking, the
// weighted base fit, the consistent fit, and all three; against the first (the baseline, the signal processing
// alone) in the same run, so that a ratio, not a time, says where it goes.
#include <benchmark/benchmark.h>

#include <cmath>

#include "arm_identify/consistent_fit.hpp"
#include "arm_math/fourier_trajectory.hpp"

namespace {

arm::RigidBodyParams arm_() {
  arm::RigidBodyParams p = arm::RigidBodyParams::lectureArm({0.2, 0.2, 0.02}, 0.6, 0.4, 0.3, 9.81);
  p.links[0] = {0.8, 0.09, 3e-3, 0.01};
  p.armature_kg_m2 = arm::JointVector(2e-3, 1.5e-3, 1e-4);
  p.viscous_Nm_s_rad = arm::JointVector(0.05, 0.03, 0.002);
  p.coulomb_Nm = arm::JointVector(0.04, 0.03, 0.003);
  return p;
}

// Six periods of a 10 s excitation, the arm following it exactly.
const arm::Recording& recording() {
  static const arm::Recording r = [] {
    arm::FourierTrajectory f;
    f.periods = 6;
    for (int j = 0; j < arm::kNumJoints; ++j) {
      for (int l = 1; l <= f.harmonics; ++l) {
        f.a[static_cast<size_t>(j)][static_cast<size_t>(l - 1)] = 0.4 * std::sin(1.7 * l + j) / l;
        f.b[static_cast<size_t>(j)][static_cast<size_t>(l - 1)] = 0.4 * std::cos(2.3 * l + 3 * j) / l;
      }
    }
    f.makeRestAtStart();
    const arm::RigidBodyDynamics dynamics(arm_());
    arm::Recording out(60001);
    for (size_t k = 0; k < out.size(); ++k) {
      out[k].t_s = static_cast<double>(k) * 1e-3;
      const arm::FourierSample s = f.sample(out[k].t_s);
      out[k].position_rad = s.position_rad;
      out[k].velocity_rad_s = s.velocity_rad_s;
      out[k].torque_Nm = dynamics.inverseDynamics(s.position_rad, s.velocity_rad_s, s.acceleration_rad_s2);
    }
    return out;
  }();
  return r;
}

arm::RegressionData stacked() {
  const arm::FilterOptions options;
  return arm::stackRegression(arm::filterMotion(recording(), options), arm::DynamicsRegressor(arm_()),
                              options.decimation);
}

void BM_FilterAndStack60s(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(stacked());
}
BENCHMARK(BM_FilterAndStack60s)->Unit(benchmark::kMillisecond);

void BM_WeightedBaseFit60s(benchmark::State& state) {
  const arm::RegressionData data = stacked();
  for (auto _ : state) benchmark::DoNotOptimize(arm::fitBaseParameters(data));
}
BENCHMARK(BM_WeightedBaseFit60s)->Unit(benchmark::kMillisecond);

void BM_ConsistentFit(benchmark::State& state) {
  const arm::BaseFit base = arm::fitBaseParameters(stacked());
  const arm::DynamicsRegressor regressor(arm_());
  const arm::RigidBodyParams prior = arm::RigidBodyParams::lectureArm({0.2, 0.2, 0.02}, 0.5, 0.5, 0.5, 9.81);
  for (auto _ : state) benchmark::DoNotOptimize(arm::fitConsistentParameters(base, regressor, prior));
}
BENCHMARK(BM_ConsistentFit)->Unit(benchmark::kMillisecond);

void BM_Estimation60s(benchmark::State& state) {
  const arm::DynamicsRegressor regressor(arm_());
  const arm::RigidBodyParams prior = arm::RigidBodyParams::lectureArm({0.2, 0.2, 0.02}, 0.5, 0.5, 0.5, 9.81);
  for (auto _ : state) {
    const arm::BaseFit base = arm::fitBaseParameters(stacked());
    benchmark::DoNotOptimize(arm::fitConsistentParameters(base, regressor, prior));
  }
}
BENCHMARK(BM_Estimation60s)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
