#pragma once
// How well parameters predict the torque of a run they were not fitted on: the model's inverse dynamics on the
// filtered motion, filtered once more as the measured torque was (FilteredMotion::filterLikeTheTorque), against
// the measured torque, over the ticks a fit would use.
#include <vector>

#include "arm_identify/filtered_motion.hpp"
#include "arm_math/rigid_body_model.hpp"

namespace arm {

struct TorqueValidation {
  JointVector rms_Nm = JointVector::Zero();  // of predicted - measured
  // rms_Nm / the measured torque's RMS (validation_nrms). The RMS rather than the range: a range follows one
  // peak (a velocity reversal's Coulomb step, a spike), the RMS the whole run; it is the stricter of the two
  // (a sinusoid's range is 2.8 times its RMS).
  JointVector nrms = JointVector::Zero();
  // For a plot, every tick of the fit's range.
  std::vector<double> t_s;
  std::vector<JointVector> predicted_Nm, measured_Nm;
  int samples() const { return static_cast<int>(t_s.size()); }
};

TorqueValidation validateTorque(const RigidBodyParams& params, const FilteredMotion& motion);
// Needs a recording that recordingProblem accepts.
TorqueValidation validateTorque(const RigidBodyParams& params, const Recording& recording,
                                const FilterOptions& options);

}  // namespace arm
