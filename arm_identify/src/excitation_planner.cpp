#include "arm_identify/excitation_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "arm_identify/excitation_conditioning.hpp"

namespace arm {

namespace {

constexpr double kInfeasibleCost = 1e12;  // times how far past its bound the hold torque is
constexpr double kUnexcitedCost = 1e11;   // fits, but leaves a parameter unseen
constexpr double kInitialStep = 0.3;      // of a joint's unit coefficient vector, and of a quarter of its range
constexpr int kReportSamples = 1000;      // per period, for the reported condition number
constexpr std::uint64_t kStreamStride = 0x9E3779B97F4A7C15ULL;  // the golden ratio's bits: seeds far apart

// Uniform and normal numbers from mt19937_64, whose output the standard fixes: the same plan on every library.
class SeededRandom {
 public:
  explicit SeededRandom(std::uint64_t seed) : engine_(seed) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double normal() {                                                              // Box-Muller
    const double u = 1.0 - uniform(), v = uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(6.283185307179586 * v);
  }

 private:
  std::mt19937_64 engine_;
};

ExcitationVerdict checkOptions(const ExcitationOptions& o) {
  if (!(o.amplitude_scale > 0.0 && o.amplitude_scale <= 1.0)) {
    return ExcitationVerdict::badOption("amplitude_scale", o.amplitude_scale, "in (0, 1]");
  }
  if (o.variant < 0) return ExcitationVerdict::badOption("variant", o.variant, "0 or more");
  if (o.restarts < 1) return ExcitationVerdict::badOption("restarts", o.restarts, "at least 1");
  if (o.iterations < 0) return ExcitationVerdict::badOption("iterations", o.iterations, "0 or more");
  if (o.samples < 0) return ExcitationVerdict::badOption("samples", o.samples, "0 (automatic) or more");
  if (!(o.max_condition_number > 1.0))
    return ExcitationVerdict::badOption("max_condition_number", o.max_condition_number, "above 1");
  return {};
}

// Each joint's coefficients to unit length: the fit scales them anyway, and so the step size keeps its meaning.
void normalise(FourierTrajectory& shape) {
  for (size_t i = 0; i < kNumJoints; ++i) {
    double squares = 0.0;
    for (int l = 0; l < shape.harmonics; ++l) squares += shape.a[i][l] * shape.a[i][l] + shape.b[i][l] * shape.b[i][l];
    if (squares <= 0.0) continue;
    const double norm = std::sqrt(squares);
    for (int l = 0; l < shape.harmonics; ++l) {
      shape.a[i][l] /= norm;
      shape.b[i][l] /= norm;
    }
  }
}

class ExcitationSearch {
 public:
  ExcitationSearch(const ExcitationLimits& limits, const ExcitationOptions& options, const FourierTrajectory& frame)
      : samples_(options.samples > 0 ? options.samples : 24 * options.harmonics),
        fit_(limits, options.margins, options.amplitude_scale, samples_),
        conditioning_(limits.model),
        frame_(frame),
        low_(limits.joint_min_rad.array() + options.margins.position_margin_rad),
        high_(limits.joint_max_rad.array() - options.margins.position_margin_rad) {}

  // The condition number of the shape fitted to the limits, or a cost above any that shows how far it is off.
  double cost(const FourierTrajectory& shape) {
    ++evaluations_;
    FourierTrajectory fitted = shape;
    fitted.makeRestAtStart();
    const ExcitationVerdict verdict = fit_.fit(fitted);
    if (!verdict.ok()) return kInfeasibleCost * (verdict.bound > 0.0 ? verdict.value / verdict.bound : 10.0);
    const double cond = conditioning_.conditionNumber(fitted, samples_);
    return std::isfinite(cond) ? cond : kUnexcitedCost;
  }

  // Restart 0 starts in the middle of the ranges, the others anywhere in them; the coefficients fall with the
  // harmonic, as a smooth motion's do.
  FourierTrajectory randomShape(SeededRandom& random, int restart) const {
    FourierTrajectory shape = frame_;
    for (size_t i = 0; i < kNumJoints; ++i) {
      for (int l = 0; l < shape.harmonics; ++l) {
        shape.a[i][l] = random.normal() / (l + 1);
        shape.b[i][l] = random.normal() / (l + 1);
      }
      const auto j = static_cast<Eigen::Index>(i);
      shape.q_start[j] = low_[j] + (restart == 0 ? 0.5 : random.uniform()) * (high_[j] - low_[j]);
    }
    normalise(shape);
    return shape;
  }

  FourierTrajectory mutated(const FourierTrajectory& shape, double step, SeededRandom& random) const {
    FourierTrajectory next = shape;
    for (size_t i = 0; i < kNumJoints; ++i) {
      for (int l = 0; l < next.harmonics; ++l) {
        next.a[i][l] += step * random.normal();
        next.b[i][l] += step * random.normal();
      }
      const auto j = static_cast<Eigen::Index>(i);
      next.q_start[j] =
          std::clamp(next.q_start[j] + step * 0.25 * (high_[j] - low_[j]) * random.normal(), low_[j], high_[j]);
    }
    normalise(next);
    return next;
  }

  const RegressorConditioning& conditioning() const { return conditioning_; }
  int evaluations() const { return evaluations_; }

 private:
  int samples_;  // first: fit_ is made with it
  ExcitationFit fit_;
  RegressorConditioning conditioning_;
  FourierTrajectory frame_;
  JointVector low_, high_;
  int evaluations_ = 0;
};

// A (1+1) evolution strategy with the one-fifth success rule: a success widens the step, four failures narrow it
// as much, so it settles where one step in five succeeds.
FourierTrajectory improve(ExcitationSearch& search, FourierTrajectory shape, double& cost, int iterations,
                          SeededRandom& random) {
  const double dimension = 2.0 * kNumJoints * shape.harmonics + kNumJoints;
  const double widen = std::exp(1.0 / std::sqrt(dimension + 1.0)), narrow = std::pow(widen, -0.25);
  double step = kInitialStep;
  for (int k = 0; k < iterations; ++k) {
    const FourierTrajectory next = search.mutated(shape, step, random);
    const double next_cost = search.cost(next);
    if (next_cost <= cost) {
      shape = next;
      cost = next_cost;
      step = std::min(step * widen, 1.0);
    } else {
      step = std::max(step * narrow, 1e-4);
    }
  }
  return shape;
}

}  // namespace

std::string ExcitationPlan::reason() const {
  std::string text = describe(verdict);
  if (verdict.fault != ExcitationFault::PoorlyConditioned) return text;
  text += " (what sets each joint's amplitude:";
  for (int i = 0; i < kNumJoints; ++i) {
    text += (i == 0 ? " joint " : ", joint ") + std::to_string(i + 1) + ": ";
    text += toString(bound_by[static_cast<size_t>(i)]);
  }
  return text + ")";
}

ExcitationPlan planExcitation(const ExcitationLimits& limits, const ExcitationOptions& options) {
  ExcitationPlan plan;
  plan.verdict = checkOptions(options);
  FourierTrajectory frame;
  frame.base_frequency_hz = options.base_frequency_hz * (1.0 + 0.25 * options.variant);
  frame.harmonics = options.harmonics;
  frame.periods = options.periods;
  if (plan.verdict.ok()) plan.verdict = checkTrajectoryFields(frame);
  if (plan.verdict.ok()) plan.verdict = checkMargins(limits, options.margins);
  if (!plan.verdict.ok()) return plan;
  ExcitationSearch search(limits, options, frame);

  FourierTrajectory best;
  double best_cost = std::numeric_limits<double>::infinity();
  plan.start_condition_number = std::numeric_limits<double>::infinity();
  for (int restart = 0; restart < options.restarts; ++restart) {
    // A stream of its own per restart: more iterations in one leave the others' starts as they were.
    SeededRandom random(options.seed + kStreamStride * static_cast<std::uint64_t>(options.variant * 1000 + restart));
    FourierTrajectory shape = search.randomShape(random, restart);
    double cost = search.cost(shape);
    if (cost < kUnexcitedCost) plan.start_condition_number = std::min(plan.start_condition_number, cost);
    shape = improve(search, shape, cost, options.iterations, random);
    if (cost < best_cost) {
      best = shape;
      best_cost = cost;
    }
  }
  plan.evaluations = search.evaluations();
  plan.unexcited_parameters = search.conditioning().unexcited();

  // The best shape fitted again on the check's dense samples, then checked whole as anything played is.
  best.makeRestAtStart();
  plan.verdict = ExcitationFit(limits, options.margins, options.amplitude_scale, kExcitationCheckSamples)
                     .fit(best, &plan.bound_by);
  plan.duration_s = best.duration_s();
  if (!plan.ok()) {  // nothing fits: the plan holds no motion that could be played by mistake
    best.a = {};
    best.b = {};
    plan.trajectory = best;
    return plan;
  }
  plan.trajectory = best;
  const ExcitationCheck check = checkExcitation(best, limits, options.margins);
  plan.verdict = check.verdict;
  plan.extremes = check.extremes;
  plan.peak_torque_Nm = check.peak_torque_Nm;
  plan.condition_number = search.conditioning().conditionNumber(best, kReportSamples);
  if (plan.ok() && !(plan.condition_number <= options.max_condition_number)) {
    plan.verdict.fault = ExcitationFault::PoorlyConditioned;
    plan.verdict.value = plan.condition_number;
    plan.verdict.bound = plan.verdict.limit = options.max_condition_number;
  }
  return plan;
}

}  // namespace arm
