#include "velocity_loop_check.hpp"

#include <cstdio>

#include "arm_math/inertia_survey.hpp"

namespace arm {
namespace {

}  // namespace

std::string VelocityLoopCheck::describe() const {
  char text[320];
  std::snprintf(text, sizeof text, "joint %d: velocity loop gain %.4g, limit %.4g with %d tick%s of delay%s", joint + 1,
                loop_gain, limit, loop.delay_ticks, loop.delay_ticks == 1 ? "" : "s",
                stable ? "" : ": UNSTABLE");
  return text;
}

std::array<VelocityLoopCheck, kNumJoints> checkVelocityLoops(const SystemConfig& config) {
  const double dt = config.loop.period_s();
  const auto model = makeDynamicsModel(config.dynamics);
  const ControllerConfig& c = config.controller;
  const JointVector inverse_inertia = surveyInertia(*model).largest_inverse_inertia;
  std::array<VelocityLoopCheck, kNumJoints> checks;
  for (int i = 0; i < kNumJoints; ++i) {
    VelocityLoopCheck& check = checks[static_cast<size_t>(i)];
    check.joint = i;
    VelocityLoop& loop = check.loop;
    loop.period_s = dt;
    loop.delay_ticks = c.worst_case_delay_ticks;
    if (c.law == ControlLaw::ComputedTorque) {
      loop.plant_gain = dt;  // w(k+1) = w(k) + dT a(k - d)
      loop.kp = c.computed_torque.velocityGain()[i];
      loop.ki = c.computed_torque.integralGain()[i];
    } else {
      check.inertia_kg_m2 = 1.0 / inverse_inertia[i];
      loop.plant_gain = dt * inverse_inertia[i];
      if (config.dynamics.model == DynamicsModelKind::Seed) {
        const SeedModelConfig& seed = config.dynamics.seed;
        // The seed model's own damping: w(k+1) = (1 - b L dT / M) w(k) + dT T / (M L).
        const double mass = check.inertia_kg_m2 / seed.link_lengths_m[static_cast<size_t>(i)];
        loop.plant_pole = 1.0 - seed.damping * seed.link_lengths_m[static_cast<size_t>(i)] * dt / mass;
      }
      loop.kp = c.joint_control.velocity.kp[i];
      loop.ki = c.joint_control.velocity.ki[i];
    }
    check.loop_gain = loop.loopGain();
    check.limit = loopGainLimit(loop);
    check.stable = isStable(loop);
  }
  return checks;
}

std::string enforceStableVelocityLoops(const SystemConfig& config) {
  const auto checks = checkVelocityLoops(config);
  std::string summary;
  std::string failures;
  for (const VelocityLoopCheck& check : checks) {
    summary += (summary.empty() ? "" : "; ") + check.describe();
    if (check.stable) continue;
    char text[400];
    const char* gains = config.controller.law == ControlLaw::ComputedTorque
                            ? "controller.computed_torque.velocity_bandwidth_hz"
                            : "controller.velocity_kp";
    std::snprintf(text, sizeof text,
                  "joint %d's velocity loop is unstable with %d tick%s of delay at %.6g Hz: loop gain %.4g, limit %.4g "
                  "(lower %s[%d] by %.3gx or more)",
                  check.joint + 1, check.loop.delay_ticks, check.loop.delay_ticks == 1 ? "" : "s",
                  config.loop.rate_hz, check.loop_gain, check.limit, gains, check.joint,
                  check.loop_gain / check.limit);
    failures += (failures.empty() ? "" : "; ") + std::string(text);
  }
  if (config.controller.law == ControlLaw::ComputedTorque) {
    // A cascade works when each inner loop is faster than the one around it; the check above sees only the
    // velocity loop, so the position loop and the PI's zero are held to that rule.
    const ComputedTorqueConfig& ct = config.controller.computed_torque;
    for (const auto& [name, bandwidth] : {std::pair{"position", &ct.position_bandwidth_hz},
                                          std::pair{"integral", &ct.integral_bandwidth_hz}}) {
      for (int i = 0; i < kNumJoints; ++i) {
        if ((*bandwidth)[i] <= 0.5 * ct.velocity_bandwidth_hz[i]) continue;
        char text[300];
        std::snprintf(text, sizeof text,
                      "joint %d's %s bandwidth %.4g Hz is above half its velocity bandwidth %.4g Hz "
                      "(controller.computed_torque.%s_bandwidth_hz[%d]): the cascade would ring",
                      i + 1, name, (*bandwidth)[i], ct.velocity_bandwidth_hz[i], name, i);
        failures += (failures.empty() ? "" : "; ") + std::string(text);
      }
    }
  }
  if (failures.empty()) return "velocity loops stable: " + summary;
  if (config.controller.allow_unstable) return "controller.allow_unstable = true, starting anyway: " + failures;
  throw ConfigError("controller law \"" + std::string(toString(config.controller.law)) + "\" on model \"" +
                    toString(config.dynamics.model) + "\": " + failures +
                    "; or set controller.allow_unstable = true to start anyway");
}

}  // namespace arm
