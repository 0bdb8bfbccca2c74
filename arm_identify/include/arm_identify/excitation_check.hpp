#pragma once
// The whole check of an excitation before it moves the arm: a sound trajectory, at rest at its start (and so at
// every whole period's end), inside the joint ranges, the speed, acceleration and torque bounds, sampled densely
// over one period. A failure is a code with the joint, the value and the bound; describe() words it.
#include <string>

#include "arm_identify/excitation_limits.hpp"
#include "arm_math/fourier_trajectory.hpp"

namespace arm {

enum class ExcitationFault {
  None,
  BadOption,            // an option or trajectory field out of its range (`option`, `expected`)
  NotAtRest,            // speed (or acceleration) at t = 0
  JointRangeTooNarrow,  // the range is no wider than the margins at its two ends
  BelowJointMin,
  AboveJointMax,
  TooFast,
  TooMuchAcceleration,
  TooMuchTorque,
  HoldTorqueTooHigh,  // holding the arm still at the start pose already takes more than the bound
  PoorlyConditioned,  // the best trajectory within the limits still excites the parameters too little
};
const char* toString(ExcitationFault fault);

struct ExcitationVerdict {
  ExcitationFault fault = ExcitationFault::None;
  int joint = -1;             // 0-based; -1 when no joint
  double value = 0.0;         // what the trajectory reaches
  double bound = 0.0;         // what it may reach: the limit with its margin or share
  double limit = 0.0;         // the configured limit the bound comes from
  const char* option = "";    // BadOption: the option's name
  const char* expected = "";  // BadOption: its range
  bool ok() const { return fault == ExcitationFault::None; }
  static ExcitationVerdict badOption(const char* option, double value, const char* expected) {
    return {ExcitationFault::BadOption, -1, value, 0.0, 0.0, option, expected};
  }
};
// One sentence naming the limit (its config key or option), the value and the bound.
std::string describe(const ExcitationVerdict& verdict);

struct ExcitationCheck {
  ExcitationVerdict verdict;
  FourierExtremes extremes;
  JointVector peak_torque_Nm = JointVector::Zero();  // |model torque|, largest over the period
};

inline constexpr int kExcitationCheckSamples = 5000;      // per period
inline constexpr double kExcitationRestTolerance = 1e-9;  // rad/s and rad/s^2 at t = 0

ExcitationCheck checkExcitation(const FourierTrajectory& trajectory, const ExcitationLimits& limits,
                                const ExcitationMargins& margins, int samples = kExcitationCheckSamples);

// The trajectory's own fields: a base frequency above 0, 1 to 8 harmonics, a whole period or more, finite values.
ExcitationVerdict checkTrajectoryFields(const FourierTrajectory& trajectory);

// The checks that need no trajectory: the margins are sane and every joint's range is wider than its margins.
ExcitationVerdict checkMargins(const ExcitationLimits& limits, const ExcitationMargins& margins);

}  // namespace arm
