#include "fallback_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "arm_math/angles.hpp"
#include "arm_math/drive_hold_stability.hpp"
#include "arm_math/inertia_survey.hpp"
#include "velocity_loop_check.hpp"

namespace arm {
namespace {

// What the model says of one joint over the arm's configurations.
struct JointSurvey {
  double lightest_kg_m2 = 0.0;  // 1 / max (M^-1)_ii
  double min_diagonal = std::numeric_limits<double>::infinity();  // M_ii, which the reaction's gains scale by
  double max_diagonal = 0.0;
  double gravity_slope = 0.0;   // max |d g_i / d q_i|
  double friction_slope = 0.0;  // the viscous part of the friction, away from zero velocity
};

// Every 15 degrees of each joint: gravity is a sum of sinusoids of the angles, whose largest slope the grid finds
// to within 1 %.
constexpr int kGrid = 24;

std::array<JointSurvey, kNumJoints> survey(const DynamicsModel& model) {
  std::array<JointSurvey, kNumJoints> joints;
  const JointVector inverse = surveyInertia(model).largest_inverse_inertia;
  constexpr double kStep = 1e-5;
  for (int a = 0; a < kGrid; ++a) {
    for (int b = 0; b < kGrid; ++b) {
      for (int c = 0; c < kGrid; ++c) {
        const JointVector q(kTwoPi * a / kGrid, kTwoPi * b / kGrid, kTwoPi * c / kGrid);
        const JointMatrix m = model.massMatrix(q);
        for (int i = 0; i < kNumJoints; ++i) {
          JointSurvey& s = joints[static_cast<size_t>(i)];
          s.min_diagonal = std::min(s.min_diagonal, m(i, i));
          s.max_diagonal = std::max(s.max_diagonal, m(i, i));
          JointVector up = q;
          JointVector down = q;
          up[i] += kStep;
          down[i] -= kStep;
          const double slope = (model.motionBias(up, JointVector::Zero())[i] -
                                model.motionBias(down, JointVector::Zero())[i]) / (2.0 * kStep);
          s.gravity_slope = std::max(s.gravity_slope, std::abs(slope));
        }
      }
    }
  }
  for (int i = 0; i < kNumJoints; ++i) {
    JointSurvey& s = joints[static_cast<size_t>(i)];
    s.lightest_kg_m2 = inverse[i] > 0.0 ? 1.0 / inverse[i] : 0.0;
    JointVector slow = JointVector::Zero();
    JointVector fast = JointVector::Zero();
    slow[i] = 1.0;
    fast[i] = 2.0;
    s.friction_slope = std::max(0.0, model.friction(fast)[i] - model.friction(slow)[i]);
  }
  return joints;
}

FallbackCheck checkJoint(const SystemConfig& config, const ReflexSettings& reflexes, const JointSurvey& s, int joint) {
  const ReactionConfig& r = reflexes.reaction;
  FallbackCheck check;
  check.joint = joint;
  check.delay_ticks = reflexes.fallback_delay_ticks;
  DriveHoldLoop loop;
  loop.period_s = config.loop.period_s();
  loop.delay_ticks = reflexes.fallback_delay_ticks;
  // The gains scale with M_ii where the reaction starts; the joint's inertia is anywhere in its range then.
  for (const double diagonal : {s.min_diagonal, s.max_diagonal}) {
    for (const double inertia : {s.lightest_kg_m2, s.max_diagonal}) {
      for (const double gravity : {s.gravity_slope, -s.gravity_slope}) {
        for (const double friction : {0.0, s.friction_slope}) {
          for (const bool holding : {false, true}) {
            if (!(inertia > 0.0)) continue;  // no inertia to move: nothing to check
            loop.inertia_kg_m2 = inertia;
            loop.damping_Nm_s_rad = r.damping_per_s * diagonal;
            loop.stiffness_Nm_rad = holding ? r.hold_frequency_rad_s * r.hold_frequency_rad_s * diagonal : 0.0;
            loop.gravity_Nm_rad = gravity;
            loop.friction_Nm_s_rad = friction;
            check.worst_radius = std::max(check.worst_radius, spectralRadius(loop));
          }
        }
      }
    }
  }
  return check;
}

}  // namespace

std::array<FallbackCheck, kNumJoints> checkFallback(const SystemConfig& config) {
  const ReflexSettings& reflexes = config.controller.reflexes;
  const auto model = makeDynamicsModel(config.dynamics);
  const auto surveys = survey(*model);
  std::array<FallbackCheck, kNumJoints> checks;
  for (int i = 0; i < kNumJoints; ++i) checks[static_cast<size_t>(i)] = checkJoint(config, reflexes, surveys[static_cast<size_t>(i)], i);
  return checks;
}


std::string enforceStableFallback(const SystemConfig& config) {
  const ReflexSettings& reflexes = config.controller.reflexes;
  std::string failures;
  double worst = 0.0;
  const auto checks = checkFallback(config);
  for (int i = 0; i < kNumJoints; ++i) {
    const FallbackCheck& check = checks[static_cast<size_t>(i)];
    worst = std::max(worst, check.worst_radius);
    if (check.stable()) continue;
    char text[320];
    std::snprintf(text, sizeof text,
                  "joint %d's fallback hold is unstable with %d ticks of host delay (pole %.6f): raise "
                  "controller.reflexes.damping_per_s or lower controller.reflexes.fallback_delay_ticks",
                  i + 1, check.delay_ticks, check.worst_radius);
    failures += (failures.empty() ? "" : "; ") + std::string(text);
  }
  char summary[160];
  std::snprintf(summary, sizeof summary, "fallback hold stable with %d ticks of host delay (largest pole %.6f)",
                reflexes.fallback_delay_ticks, worst);
  if (failures.empty()) return summary;
  if (config.controller.allow_unstable) return "controller.allow_unstable = true, starting anyway: " + failures;
  throw ConfigError(failures);
}

int toleratedDelayTicks(const SystemConfig& config) {
  const auto checks = checkVelocityLoops(config);
  int tolerated = config.controller.worst_case_delay_ticks;
  for (int d = tolerated + 1; d <= kMaxActuationDelayTicks; ++d) {
    const bool stable = std::all_of(checks.begin(), checks.end(), [d](const VelocityLoopCheck& c) {
      VelocityLoop loop = c.loop;
      loop.delay_ticks = d;
      return isStable(loop);
    });
    if (!stable) break;
    tolerated = d;
  }
  return tolerated;
}

LoopDelayConfig peerLoopWatch(const SystemConfig& config) {
  LoopDelayConfig watch = config.controller.reflexes.supervision.loop_delay;
  watch.worst_case_delay_ticks = toleratedDelayTicks(config);
  return watch;
}

}  // namespace arm
