#include "identify_estimate.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "arm_identify/excitation_check.hpp"
#include "arm_identify/excitation_conditioning.hpp"
#include "arm_identify/regression_data.hpp"

namespace arm::armctl {
namespace {

constexpr double kFollowedShare = 0.2;
constexpr double kMinRunPeriods = 0.5;  // a run shorter than half its excitation's period excites too little
constexpr int kMinRunTicks = 100;
// The validation must compare something: at least this many ticks left once the filter's edges are trimmed.
constexpr int kMinValidationTicks = 500;
// The zero-phase filter's cutoff must stay well below the loop's Nyquist frequency (half its rate).
constexpr double kMaxCutoffShareOfRate = 0.4;
constexpr double kMinCutoff_hz = 0.05;

std::string runProblem(const ExcitationRecording& run, double period_s, double max_gap_periods) {
  // What a log says was played is checked as the planner checks it: a log may come from anywhere.
  if (const ExcitationVerdict fields = checkTrajectoryFields(run.trajectory); !fields.ok()) {
    return "the " + run.name + " excitation in the log: " + describe(fields);
  }
  if (!run.completed) {
    return fmt::format("the {} run did not run to its end{}", run.name, run.ended.empty() ? "" : ": " + run.ended);
  }
  if (!run.torque.problem.empty()) return "the " + run.name + " run: " + run.torque.problem;
  const int min_ticks = std::max(kMinRunTicks, static_cast<int>(kMinRunPeriods * run.trajectory.period_s() / period_s));
  if (const std::string problem = recordingProblem(run.ticks, period_s, min_ticks, max_gap_periods); !problem.empty()) {
    return "the " + run.name + " run: " + problem;
  }
  return followedProblem(run);
}

}  // namespace

std::string followedProblem(const ExcitationRecording& run) {
  const FourierExtremes planned = extremesOf(run.trajectory, 1000);
  JointVector low = JointVector::Constant(1e300), high = JointVector::Constant(-1e300);
  for (const RecordedTick& tick : run.ticks) {
    low = low.cwiseMin(tick.position_rad);
    high = high.cwiseMax(tick.position_rad);
  }
  for (int j = 0; j < kNumJoints; ++j) {
    const double asked = planned.max_position_rad[j] - planned.min_position_rad[j];
    const double moved = run.ticks.empty() ? 0.0 : high[j] - low[j];
    if (moved < kFollowedShare * asked) {
      return fmt::format("joint {} moved {:.4f} rad of the {:.4f} rad the {} excitation asks: the arm did not "
                         "follow (brakes on, a drive disarmed, or the plant not taking commands?)",
                         j + 1, moved, asked, run.name);
    }
  }
  return "";
}

Identification identifyArm(const ExcitationRecording& identify, const ExcitationRecording& validate,
                           const RigidBodyParams& prior, const FilterOptions& filter, double max_gap_periods) {
  Identification result;
  const double rate_hz = 1.0 / filter.period_s;
  if (!(filter.cutoff_hz >= kMinCutoff_hz && filter.cutoff_hz <= kMaxCutoffShareOfRate * rate_hz)) {
    result.error = fmt::format("the filter's cutoff {} Hz: it must be {} Hz to {} Hz, 0.4 of the loop's {} Hz",
                               filter.cutoff_hz, kMinCutoff_hz, kMaxCutoffShareOfRate * rate_hz, rate_hz);
    return result;
  }
  for (const ExcitationRecording* run : {&identify, &validate}) {
    if (std::string problem = runProblem(*run, filter.period_s, max_gap_periods); !problem.empty()) {
      result.error = std::move(problem);
      return result;
    }
  }
  if (identify.torque.reported != validate.torque.reported) {
    result.error = "the drives reported their torque in one run and not in the other: the two runs' torques would not "
                   "compare";
    return result;
  }
  result.torque = identify.torque;
  result.ticks = static_cast<int>(identify.ticks.size());
  result.duration_s = identify.ticks.back().t_s - identify.ticks.front().t_s;
  FilterOptions aligned = filter;
  aligned.torque_at_ticks = identify.torque.reported;  // the reports were placed where they act
  const DynamicsRegressor regressor(prior);
  const FilteredMotion motion = filterMotion(identify.ticks, aligned);
  const RegressionData data = stackRegression(motion, regressor, filter.decimation);
  if (!data.regressor.allFinite() || !data.torque_Nm.allFinite()) {
    result.error = "the filtered recording is not finite: check --cutoff and the recorded values";
    return result;
  }
  BaseFitOptions options;
  options.prior = regressor.baseOf(prior);  // what no motion of this arm shows keeps the config's value
  options.unseen_by_any_motion = unexcitedBaseParameters(regressor);
  result.base = fitBaseParameters(data, options);
  if (!result.base.ok()) {
    result.error = "the fit: " + result.base.reason;
    return result;
  }
  result.consistent = fitConsistentParameters(result.base, regressor, prior);
  if (!result.consistent.ok()) {
    result.error = "the physically consistent fit: " + result.consistent.reason;
    return result;
  }
  result.validation = validateTorque(result.consistent.params, validate.ticks, aligned);
  if (result.validation.samples() < kMinValidationTicks || !result.validation.nrms.allFinite()) {
    result.error = fmt::format("the validation run leaves {} ticks once the filter's {} s at each end are dropped: "
                               "it needs {}; play a longer one (a lower --base-frequency) or raise --cutoff",
                               result.validation.samples(), motion.filter ? motion.filter->edgeTicks() * filter.period_s : 0.0,
                               kMinValidationTicks);
  }
  return result;
}

}  // namespace arm::armctl
