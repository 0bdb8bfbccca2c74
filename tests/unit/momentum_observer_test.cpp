// The momentum observer against the plant's own models stepping: zero residual with an exact model at full torque,
// the first-order response to a step of external torque, and the residual that model errors leave (which the
// collision thresholds must allow for). Each figure a test measures is printed, for docs and thresholds.
#include "arm_math/momentum_observer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "arm_math/rigid_body_model.hpp"
#include "arm_math/seed_model.hpp"

namespace arm {
namespace {

constexpr double kPeriod_s = 0.001;

// config/physical-arm.toml: the lecture's arm as a rigid body, with friction, and its actuators' limits.
RigidBodyParams physicalArm() {
  RigidBodyParams p = RigidBodyParams::lectureArm({0.2, 0.2, 0.02}, 0.5, 0.5, 0.5, 9.81);
  p.viscous_Nm_s_rad = {0.032, 0.032, 0.00032};
  p.coulomb_Nm = {0.02, 0.02, 0.0005};
  return p;
}
const JointVector kPhysicalLimit_Nm{10.0, 5.0, 0.5};

// A fast move at full torque: a stiff PD law to a square wave of +-1 rad (period 0.4 s, each joint shifted),
// clamped at the actuators' limits, so that the torque sits at the limit for most of each swing.
JointVector fastMoveTorque(const JointVector& q, const JointVector& w, long tick, const JointVector& limit_Nm) {
  JointVector torque;
  for (int i = 0; i < kNumJoints; ++i) {
    const bool high = ((tick + 70 * i) / 200) % 2 == 0;
    const double target = high ? 1.0 : -1.0;
    const double wanted = limit_Nm[i] * (20.0 * (target - q[i]) - 2.0 * w[i]);
    torque[i] = std::clamp(wanted, -limit_Nm[i], limit_Nm[i]);
  }
  return torque;
}

struct MoveRun {
  double max_residual_Nm = 0.0;
  JointVector max_abs_residual_Nm = JointVector::Zero();
  double max_speed_rad_s = 0.0;
  double torque_at_limit_fraction = 0.0;
};

// The plant steps `plant` under the fast move plus `external_Nm`; the observer over `model` sees only the
// applied torque. Residuals are taken after `settle_ticks`.
MoveRun runFastMove(const DynamicsModel& plant, const DynamicsModel& model, const JointVector& limit_Nm, long ticks,
                const JointVector& external_Nm = JointVector::Zero(), long settle_ticks = 0) {
  MomentumObserver observer(model, {50.0, kPeriod_s});
  JointState state;
  state.position_rad = {0.3, -0.4, 0.5};
  observer.reset(state.position_rad, state.velocity_rad_s);
  MoveRun run;
  long at_limit = 0;
  for (long k = 0; k < ticks; ++k) {
    const JointVector torque = fastMoveTorque(state.position_rad, state.velocity_rad_s, k, limit_Nm);
    at_limit += (torque.cwiseAbs() - limit_Nm).cwiseAbs().maxCoeff() < 1e-12 ? 1 : 0;
    plant.step(state, torque + external_Nm);
    const JointVector r = observer.update(state.position_rad, state.velocity_rad_s, torque) - external_Nm;
    run.max_speed_rad_s = std::max(run.max_speed_rad_s, state.velocity_rad_s.cwiseAbs().maxCoeff());
    if (k < settle_ticks) continue;
    run.max_abs_residual_Nm = run.max_abs_residual_Nm.cwiseMax(r.cwiseAbs());
  }
  run.max_residual_Nm = run.max_abs_residual_Nm.maxCoeff();
  run.torque_at_limit_fraction = static_cast<double>(at_limit) / static_cast<double>(ticks);
  return run;
}

void print(const char* what, const MoveRun& run) {
  std::printf("%s: max |residual| %.3g %.3g %.3g N m, max speed %.3g rad/s, all torques at the limit %.0f %% of ticks\n",
              what, run.max_abs_residual_Nm[0], run.max_abs_residual_Nm[1], run.max_abs_residual_Nm[2],
              run.max_speed_rad_s, 100.0 * run.torque_at_limit_fraction);
}

TEST(MomentumObserver, RefusesAGainOrPeriodThatIsNotPositive) {
  const SeedModel model{SeedModelConfig{}};
  EXPECT_THROW(MomentumObserver(model, {0.0, kPeriod_s}), std::invalid_argument);
  EXPECT_THROW(MomentumObserver(model, {50.0, -1.0}), std::invalid_argument);
  EXPECT_THROW(MomentumObserver(model, {NAN, kPeriod_s}), std::invalid_argument);
}

TEST(MomentumObserver, SeedModelExactIsZeroBitForBitAtFullTorque) {
  const SeedModel model{SeedModelConfig{}};
  const MoveRun run = runFastMove(model, model, JointVector::Constant(20.0), 2000);
  print("seed, exact model", run);
  EXPECT_GT(run.max_speed_rad_s, 10.0);
  EXPECT_GT(run.torque_at_limit_fraction, 0.3);
  EXPECT_EQ(run.max_residual_Nm, 0.0);
}

TEST(MomentumObserver, RigidBodyExactIsZeroAtFullTorque) {
  const RigidBodyModel model(physicalArm(), kPeriod_s, 4);
  const MoveRun run = runFastMove(model, model, kPhysicalLimit_Nm, 2000);
  print("rigid_body, exact model (4 RK4 substeps)", run);
  EXPECT_GT(run.max_speed_rad_s, 10.0);
  EXPECT_EQ(run.max_residual_Nm, 0.0);
}

TEST(MomentumObserver, RigidBodyWithFinerPlantSubstepsStaysNearZero) {
  // The plant integrates in 16 substeps, the observer's model in 4: only the integrator's own error is left.
  const RigidBodyModel plant(physicalArm(), kPeriod_s, 16);
  const RigidBodyModel model(physicalArm(), kPeriod_s, 4);
  const MoveRun run = runFastMove(plant, model, kPhysicalLimit_Nm, 2000);
  print("rigid_body, plant 16 substeps, observer 4", run);
  EXPECT_GT(run.max_speed_rad_s, 10.0);
  EXPECT_LT(run.max_residual_Nm, 0.01);
}

// The arm held at its start by a 5 Hz computed-torque PD law: an external torque deflects it a little, and the
// law's torque (the observer's input) settles against it.
JointVector holdingTorque(const DynamicsModel& model, const JointState& state, const JointVector& q0) {
  const double omega = 2.0 * 3.141592653589793 * 5.0;
  const JointVector& q = state.position_rad;
  const JointVector& w = state.velocity_rad_s;
  return model.massMatrix(q) * (omega * omega * (q0 - q) - 1.4 * omega * w) + model.bias(q, w);
}

TEST(MomentumObserver, AStepOfExternalTorqueIsAFirstOrderResponse) {
  for (const double gain : {50.0, 100.0}) {
    const SeedModel seed{SeedModelConfig{}};
    const RigidBodyModel rigid(physicalArm(), kPeriod_s, 4);
    for (const DynamicsModel* model : {static_cast<const DynamicsModel*>(&seed), static_cast<const DynamicsModel*>(&rigid)}) {
      MomentumObserver observer(*model, {gain, kPeriod_s});
      const JointVector q0{0.2, 0.1, -0.3};
      JointState state;
      state.position_rad = q0;
      observer.reset(state.position_rad, state.velocity_rad_s);
      const JointVector external{0.4, -0.3, 0.05};
      int half_tick = -1;
      double worst_gap = 0.0;  // from the continuous response, as a fraction of the step
      JointVector r = JointVector::Zero();
      for (int k = 1; k <= 200; ++k) {
        const JointVector torque = holdingTorque(*model, state, q0);
        model->step(state, torque + external);
        r = observer.update(state.position_rad, state.velocity_rad_s, torque);
        const double expected = 1.0 - std::exp(-gain * k * kPeriod_s);
        worst_gap = std::max(worst_gap, (r.cwiseQuotient(external).array() - expected).abs().maxCoeff());
        if (half_tick < 0 && (r.cwiseQuotient(external).array() >= 0.5).all()) half_tick = k;
      }
      const double half_s = std::log(2.0) / gain;
      std::printf("%s, K = %g /s: crosses half the step at tick %d (ln 2 / K = %.2f ms); off 1 - exp(-K t) by at most "
                  "%.2g of the step\n", model->name(), gain, half_tick, 1e3 * half_s, worst_gap);
      EXPECT_NEAR(half_tick * kPeriod_s, half_s, 1.5 * kPeriod_s);
      // The seed model's Euler step is linear in the torque: exact. The rigid body's stiff Coulomb friction (tanh
      // over 0.01 rad/s) makes one tick's prediction miss a few % of the push as the arm leaves rest (measured
      // 3.6 % at K = 50, 5.5 % at K = 100), then about 1 %.
      EXPECT_LT(worst_gap, model == &seed ? 1e-12 : 0.06);
      EXPECT_LT((r - external).cwiseAbs().maxCoeff(), 0.01 * external.cwiseAbs().maxCoeff());
    }
  }
}

TEST(MomentumObserver, ExternalTorqueDuringAFastMoveIsSeen) {
  const RigidBodyModel model(physicalArm(), kPeriod_s, 4);
  const JointVector external{1.0, -0.5, 0.05};
  const MoveRun run = runFastMove(model, model, kPhysicalLimit_Nm, 2000, external, 200);
  print("rigid_body, exact model, steady external torque: |estimate - external|", run);
  EXPECT_LT(run.max_residual_Nm, 0.02);  // measured 0.011 N m: about 1 % of the push, as in the step above
}

TEST(MomentumObserver, APayloadErrorShowsAsABoundedResidual) {
  // The arm carries 0.1 kg at its tip (20 % of the end mass Mend) that the observer's model does not know.
  const RigidBodyModel plant(physicalArm().withPayload(0.1), kPeriod_s, 4);
  const RigidBodyModel model(physicalArm(), kPeriod_s, 4);
  const MoveRun run = runFastMove(plant, model, kPhysicalLimit_Nm, 2000);
  print("rigid_body, 0.1 kg payload unknown (20 % of Mend)", run);
  // At rest the residual is the payload's weight on each joint: 0.1 kg * 9.81 * lever <= 0.42, 0.22, 0.02 N m.
  EXPECT_GT(run.max_residual_Nm, 0.05);
  EXPECT_LT(run.max_residual_Nm, 1.5);

  SeedModelConfig heavy;
  heavy.end_mass_kg *= 1.2;
  const SeedModel seed_plant(heavy);
  const SeedModel seed_model{SeedModelConfig{}};
  const MoveRun seed_run = runFastMove(seed_plant, seed_model, JointVector::Constant(20.0), 2000);
  print("seed, Mend 20 % heavier than the model's", seed_run);
  EXPECT_GT(seed_run.max_residual_Nm, 0.05);
  EXPECT_LT(seed_run.max_residual_Nm, 5.0);
}

TEST(MomentumObserver, ReanchorKeepsTheEstimateAcrossALostState) {
  const SeedModel model{SeedModelConfig{}};
  MomentumObserver observer(model, {50.0, kPeriod_s});
  JointState state;
  observer.reset(state.position_rad, state.velocity_rad_s);
  const JointVector external{0.5, 0.5, 0.05};
  for (int k = 0; k < 100; ++k) {
    model.step(state, external);
    observer.update(state.position_rad, state.velocity_rad_s, JointVector::Zero());
  }
  const JointVector before = observer.externalTorque();
  model.step(state, external);  // this state is lost
  model.step(state, external);
  observer.reanchor(state.position_rad, state.velocity_rad_s);
  EXPECT_EQ(observer.externalTorque(), before);
  model.step(state, external);
  observer.update(state.position_rad, state.velocity_rad_s, JointVector::Zero());
  EXPECT_NEAR((observer.innovation() - external).cwiseAbs().maxCoeff(), 0.0, 1e-9);
}

TEST(MomentumObserver, FirstUpdateWithoutResetStartsThere) {
  const SeedModel model{SeedModelConfig{}};
  MomentumObserver observer(model, {50.0, kPeriod_s});
  EXPECT_EQ(observer.update(JointVector(1, 2, 3), JointVector(4, 5, 6), JointVector::Zero()), JointVector::Zero());
}

}  // namespace
}  // namespace arm
