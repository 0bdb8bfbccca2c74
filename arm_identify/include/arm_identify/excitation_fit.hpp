#pragma once
// Fits a trajectory's shape into the limits, so that the planner searches shapes only: each joint's
// coefficients are scaled to the most its position room, speed and acceleration bounds allow (q - q_start, q'
// and q'' scale with them exactly), then all joints together down until the model's torque fits (gravity makes
// that not linear, so by bisection).
#include <array>
#include <vector>

#include "arm_identify/excitation_check.hpp"

namespace arm {

// What set a joint's amplitude.
enum class AmplitudeBound { None, Position, Speed, Acceleration, Torque };
const char* toString(AmplitudeBound bound);
using AmplitudeBounds = std::array<AmplitudeBound, kNumJoints>;

class ExcitationFit {
 public:
  // amplitude_scale: the share of what the limits allow that the trajectory uses. `samples` per period.
  ExcitationFit(const ExcitationLimits& limits, const ExcitationMargins& margins, double amplitude_scale, int samples);

  // Scales `trajectory`'s coefficients in place (it must be at rest at its start). Fails, with the verdict, only
  // when q_start is outside the ranges with their margins or the arm cannot even be held there.
  ExcitationVerdict fit(FourierTrajectory& trajectory, AmplitudeBounds* bound_by = nullptr) const;

  // Bounds are met to this share, so that a denser check finds no peak between the samples beyond them.
  static constexpr double kSlack = 0.998;

 private:
  double torqueRatio(const FourierTrajectory& trajectory, const JointVector& scale) const;

  ExcitationLimits limits_;
  ExcitationMargins margins_;
  RigidBodyDynamics model_;
  double amplitude_scale_;
  int samples_;
  JointVector low_, high_, speed_bound_, torque_bound_;
  mutable std::vector<FourierSample> shape_;  // the unscaled samples, kept between calls
};

}  // namespace arm
