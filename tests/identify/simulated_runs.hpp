#pragma once
// Runs of a known arm for the estimation's tests: an arm unlike the defaults, excitations, and recordings made
// from them, exact (the trajectory itself and its inverse dynamics) or simulated (the RK4 plant under computed
// torque with a tick of delay, an encoder and noise).
#include <cstdint>

#include "arm_identify/base_fit.hpp"
#include "arm_identify/recording.hpp"
#include "arm_math/fourier_trajectory.hpp"
#include "arm_math/rigid_body_model.hpp"

namespace arm::test {

// config/physical-arm.toml's lengths; masses 0.3 to 0.9 kg with centres of mass off the links' axes, inertias
// about them, armature and friction on every joint.
RigidBodyParams unusualArm();

// A 5-harmonic Fourier excitation at 0.1 Hz, at rest at its start, |q - q_start| about 1 rad, |q'| 2 rad/s;
// its coefficients drawn from `seed`, played `periods` times (10 s each).
FourierTrajectory excitation(std::uint64_t seed, int periods);

// The arm follows the trajectory exactly: q and q' are the trajectory's, the torque its inverse dynamics (the
// continuous torque under which the plant moves so), at 1 kHz.
Recording exactRun(const RigidBodyParams& arm, const FourierTrajectory& trajectory, double period_s = 1e-3);

struct MeasurementNoise {
  int encoder_counts_per_turn = 4096;                 // q quantised
  double velocity_noise_rad_s = 0.01;                 // Gaussian, standard deviation
  JointVector torque_noise_Nm{0.01, 0.005, 0.0005};   // Gaussian, on the state's torque field
  std::uint64_t seed = 1;
};

// The RK4 plant (4 substeps a tick) tracking the trajectory under computed torque from the true model plus a PD
// on the measured error; each command acts one tick after the state it answers, and the state's torque field is
// the torque acting from that state on.
Recording simulatedRun(const RigidBodyParams& arm, const FourierTrajectory& trajectory, const MeasurementNoise& noise,
                       double period_s = 1e-3);

// The base fit of a run, on the arm's lengths, filtered as `filter` says.
BaseFit baseFitOf(const Recording& run, const RigidBodyParams& shape, const FilterOptions& filter = {});

}  // namespace arm::test
