#pragma once
// A dynamic model of the arm, stepped at a fixed period. Models are chosen by name in the config.
// The same model serves the simulator (step) and a model-based controller (massMatrix, bias).
#include <Eigen/Core>

#include "arm_math/types.hpp"

namespace arm {

struct JointState {
  JointVector position_rad = JointVector::Zero();
  JointVector velocity_rad_s = JointVector::Zero();
};

using JointMatrix = Eigen::Matrix3d;

class DynamicsModel {
 public:
  virtual ~DynamicsModel() = default;
  virtual const char* name() const = 0;
  // Advances the state by one period under constant joint torques.
  virtual void step(JointState& state, const JointVector& torque_Nm) const = 0;
  // The period is integrated in this many equal substeps; substep() advances one of them, so that a
  // torque may change inside a period (actuation delay of a fraction of a tick).
  virtual int substeps() const { return 1; }
  virtual void substep(JointState& state, const JointVector& torque_Nm) const { step(state, torque_Nm); }

  // The model as a controller sees it: torque = massMatrix(q) * acceleration + bias(q, w).
  // bias holds everything but inertia: Coriolis and centrifugal terms and gravity (motionBias), and friction.
  virtual JointMatrix massMatrix(const JointVector& q) const = 0;
  virtual JointVector motionBias(const JointVector& q, const JointVector& w) const = 0;
  virtual JointVector friction(const JointVector& w) const = 0;
  JointVector bias(const JointVector& q, const JointVector& w) const { return motionBias(q, w) + friction(w); }
};

}  // namespace arm
