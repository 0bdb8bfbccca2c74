// The checks that span several keys, and those that need the whole arm (a model built from many keys).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "arm_math/angles.hpp"
#include "arm_math/inertia_survey.hpp"
#include "config/sections.hpp"

namespace arm {
namespace {

std::string text(double value) {
  char out[32];
  std::snprintf(out, sizeof out, "%.6g", value);
  return out;
}

void checkJointRanges(const JointLimits& limits) {
  for (int i = 0; i < kNumJoints; ++i) {
    if (!(limits.min_rad[i] < limits.max_rad[i])) {
      throw ConfigError("config keys 'arm.joint_min_rad' and 'arm.joint_max_rad': joint " + std::to_string(i + 1) +
                        " has min " + std::to_string(limits.min_rad[i]) + " >= max " +
                        std::to_string(limits.max_rad[i]));
    }
  }
}

// A centre of mass beyond the link's end would hang off the next joint.
void checkCentresOfMass(const RigidBodyParams& r, const ArmGeometry& geometry) {
  for (size_t i = 0; i < r.links.size(); ++i) {
    const double length = geometry.link_lengths_m[i];
    if (r.links[i].com_m > length) {
      throw ConfigError("config key 'dynamics.rigid_body.link_com_m[" + std::to_string(i) + "]': expected at most the " +
                        "link's length " + text(length) + " m (arm.link_lengths_m), got " + text(r.links[i].com_m));
    }
    if (std::abs(r.links[i].com_y_m) > length) {
      throw ConfigError("config key 'dynamics.rigid_body.link_com_m[" + std::to_string(i) + "][1]': expected the " +
                        "centre of mass at most the link's length " + text(length) + " m off its axis, got " +
                        text(r.links[i].com_y_m));
    }
  }
}

// The rigid body must be simulable: M(q) invertible in every configuration, and the friction no stiffer than
// RK4 takes at the substep (it is stable on the real axis for h lambda < 2.78).
void checkRigidBody(const DynamicsConfig& d) {
  const auto model = makeDynamicsModel(d);
  const InertiaSurvey survey = surveyInertia(*model);
  const std::string where = "q2 " + text(survey.worst_q[1] * 180.0 / kPi) + " deg, q3 " +
                            text(survey.worst_q[2] * 180.0 / kPi) + " deg";
  if (!survey.positiveDefinite()) {
    throw ConfigError("config section 'dynamics.rigid_body' (link_mass_kg, link_com_m, link_inertia_kg_m2, "
                      "armature_kg_m2): the mass matrix is singular at " + where + " (smallest eigenvalue " +
                      text(survey.smallest_eigenvalue) + " kg m^2): some joint moves no inertia there; give it "
                      "armature, or the links beyond it an inertia or a mass off the joint's axis");
  }
  const RigidBodyParams& r = d.rigid_body;
  const double h = d.period_s / d.substeps;
  for (int i = 0; i < kNumJoints; ++i) {
    const double stiffness = (r.viscous_Nm_s_rad[i] + r.coulomb_Nm[i] / r.coulomb_smoothing_rad_s) *
                             survey.largest_inverse_inertia[i];
    if (h * stiffness > 2.0) {
      throw ConfigError("config keys 'dynamics.rigid_body.coulomb_smoothing_rad_s' (" +
                        text(r.coulomb_smoothing_rad_s) + ") and 'substeps' (" + std::to_string(d.substeps) +
                        "): joint " + std::to_string(i + 1) + "'s friction changes its speed at " + text(stiffness) +
                        " /s, too stiff for RK4 at a substep of " + text(h * 1e6) +
                        " us (needs h * rate < 2); raise the smoothing or the substeps");
    }
  }
}

// Explicit Euler on the seed model's damping term is stable for b L dT / M < 2.
void checkSeed(const SeedModelConfig& seed) {
  const SeedModel model(seed);
  for (int i = 0; i < kNumJoints; ++i) {
    const double factor = seed.damping * seed.link_lengths_m[static_cast<size_t>(i)] * seed.period_s /
                          model.lumpedMass_kg()[i];
    if (factor >= 2.0) {
      throw ConfigError("config key 'dynamics.seed.damping': " + text(seed.damping) + " makes joint " +
                        std::to_string(i + 1) + "'s explicit Euler step unstable (b L dT / M = " + text(factor) +
                        ", must be below 2)");
    }
  }
}

// The plant's delay line holds a fixed number of ticks, so the longest delay depends on the rate.
void checkActuationDelay(const PlantDeviations& deviations, const LoopConfig& loop) {
  const double max_delay_us = kMaxActuationDelayTicks * loop.period_s() * 1e6;
  if (deviations.actuation_delay_us > max_delay_us) {
    throw ConfigError("config key 'plant.actuation_delay_us': expected at most " +
                      std::to_string(kMaxActuationDelayTicks) + " ticks (" + std::to_string(max_delay_us) +
                      " us at loop.rate_hz " + text(loop.rate_hz) + "), got " +
                      std::to_string(deviations.actuation_delay_us));
  }
}

void checkStateTimeout(const ControllerConfig& controller, const PlantConfig& plant) {
  if (!(controller.state_timeout_ms > plant.lockstep_resend_ms)) {
    throw ConfigError("config key 'controller.state_timeout_ms': " + std::to_string(controller.state_timeout_ms) +
                      " must exceed plant.lockstep_resend_ms (" + std::to_string(plant.lockstep_resend_ms) +
                      "), or a lockstep plant waiting for a lost command would look stale");
  }
}

// An MIT drive's position spans +-position_rad of its output and wraps beyond: every joint angle the limits allow
// must map inside it, through the joint's gear and zero offset.
void checkMitPositionRange(const CanConfig& can, const JointLimits& limits) {
  for (int i = 0; i < kNumJoints; ++i) {
    const double zero_rad = can.zero_offsets_turns[i] * kTwoPi;
    const double a = zero_rad + can.directions[static_cast<size_t>(i)] * can.gear_ratios[i] * limits.min_rad[i];
    const double b = zero_rad + can.directions[static_cast<size_t>(i)] * can.gear_ratios[i] * limits.max_rad[i];
    const double reach = std::max(std::abs(a), std::abs(b));
    if (reach > can.mit.position_rad[i]) {
      throw ConfigError("config keys 'can.mit' and 'arm.joint_min_rad' / 'arm.joint_max_rad': joint " +
                        std::to_string(i + 1) + " reaches " + text(reach) + " rad of its MIT drive (gear " +
                        text(can.gear_ratios[i]) + ", zero offset " + text(can.zero_offsets_turns[i]) +
                        " turns), beyond its +-" + text(can.mit.position_rad[i]) +
                        " rad position range: the drive's replies would wrap");
    }
  }
}

}  // namespace

void validate(const SystemConfig& config) {
  checkJointRanges(config.limits);
  checkCentresOfMass(config.dynamics.rigid_body, config.geometry);
  if (config.dynamics.model == DynamicsModelKind::RigidBody) checkRigidBody(config.dynamics);
  if (config.dynamics.model == DynamicsModelKind::Seed) checkSeed(config.dynamics.seed);
  checkActuationDelay(config.plant.deviations, config.loop);
  checkStateTimeout(config.controller, config.plant);
  if (config.can.protocol == "mit") checkMitPositionRange(config.can, config.limits);
  if (config.security.max_clock_offset_s > 3600.0) {
    throw ConfigError("security.max_clock_offset_s = " + std::to_string(config.security.max_clock_offset_s) +
                      ": at most 3600 s; a window that wide lets a capture be replayed for an hour");
  }
  if (config.security.key_file.empty() && !config.security.accept_key_file.empty()) {
    throw ConfigError("security.accept_key_file = '" + config.security.accept_key_file +
                      "' without security.key_file: a second key is for rotating the first");
  }
}

}  // namespace arm
