#include "arm_math/inertia_survey.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

#include "arm_math/angles.hpp"

namespace arm {

InertiaSurvey surveyInertia(const DynamicsModel& model, int grid_per_joint) {
  InertiaSurvey survey;
  survey.smallest_eigenvalue = std::numeric_limits<double>::infinity();
  survey.smallest_eigenvalue_ratio = std::numeric_limits<double>::infinity();
  for (int a = 0; a < grid_per_joint; ++a) {
    for (int b = 0; b < grid_per_joint; ++b) {
      const JointVector q(0.0, -kPi + kTwoPi * a / (grid_per_joint - 1), -kPi + kTwoPi * b / (grid_per_joint - 1));
      const JointMatrix m = model.massMatrix(q);
      const double lowest = Eigen::SelfAdjointEigenSolver<JointMatrix>(m, Eigen::EigenvaluesOnly).eigenvalues()[0];
      const double trace = m.trace();
      const double ratio = trace > 0.0 && std::isfinite(lowest) ? lowest / trace : 0.0;  // no inertia at all: 0
      survey.smallest_eigenvalue = std::min(survey.smallest_eigenvalue, lowest);
      if (ratio < survey.smallest_eigenvalue_ratio) {
        survey.smallest_eigenvalue_ratio = ratio;
        survey.worst_q = q;
      }
      if (!(ratio > 1e-9)) continue;  // singular here: no inverse to take
      const JointMatrix inverse = m.llt().solve(JointMatrix::Identity());
      survey.largest_inverse_inertia = survey.largest_inverse_inertia.cwiseMax(inverse.diagonal());
    }
  }
  return survey;
}

}  // namespace arm
