#pragma once
// A model's mass matrix over every configuration: M(q) depends on q2 and q3 only, so a grid over them
// covers the arm. For start-up checks (the config, the controller's stability check), not for the loop.
#include "arm_math/dynamics_model.hpp"

namespace arm {

struct InertiaSurvey {
  JointVector largest_inverse_inertia = JointVector::Zero();  // max over q of (M^-1)_ii: the joint at its lightest
  double smallest_eigenvalue = 0.0;                           // of M(q), over q
  double smallest_eigenvalue_ratio = 0.0;                     // ...against the trace at the same q
  JointVector worst_q = JointVector::Zero();                  // where that ratio is smallest
  bool positiveDefinite() const { return smallest_eigenvalue_ratio > 1e-9; }
};

// Every 5 degrees of q2 and q3 by default, both ends included.
InertiaSurvey surveyInertia(const DynamicsModel& model, int grid_per_joint = 73);

}  // namespace arm
