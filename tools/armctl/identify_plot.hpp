#pragma once
// armctl identify --plot: the validation run's measured torque against the identified model's, per joint, in one
// PNG drawn by gnuplot, as armctl plot draws a run.
#include <string>
#include <vector>

#include "arm_math/types.hpp"

namespace arm::armctl {

struct TorqueComparison {
  std::vector<double> t_s;
  std::vector<JointVector> measured_Nm;
  std::vector<JointVector> predicted_Nm;
  JointVector rms_Nm = JointVector::Zero();
  JointVector nrms = JointVector::Zero();
};

// Returns 0 when the PNG was written, 1 having said why not.
int plotTorqueComparison(const TorqueComparison& comparison, const std::string& png_path, const std::string& title);

}  // namespace arm::armctl
