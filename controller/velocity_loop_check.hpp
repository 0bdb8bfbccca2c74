#pragma once
// The start-up check of the controller's velocity loops: each joint's loop, in discrete time against the
// configured model, at the loop rate and with the configured worst-case delay, must be stable.
#include <array>
#include <string>

#include "arm_config/config.hpp"
#include "arm_math/loop_stability.hpp"

namespace arm {

struct VelocityLoopCheck {
  int joint = 0;            // 0-based
  VelocityLoop loop;        // as the check modelled it
  double inertia_kg_m2 = 0.0;  // the smallest effective inertia the joint's torque moves (lecture law)
  double loop_gain = 0.0;
  double limit = 0.0;       // the loop gain at which the loop turns unstable with this delay
  bool stable = false;
  std::string describe() const;
};

// Lecture law: the velocity PI drives the model's joint inertia directly. On the seed model that is
// M L per joint, with its damping; on the rigid body it is the smallest 1 / (M^-1)_ii over every
// configuration (the other joints free), without friction. Computed torque: the model cancels the
// inertia, and the loop is an integrator in acceleration units.
std::array<VelocityLoopCheck, kNumJoints> checkVelocityLoops(const SystemConfig& config);

// Throws ConfigError naming the joint, its loop gain and the limit, unless controller.allow_unstable;
// returns a line for the log either way.
std::string enforceStableVelocityLoops(const SystemConfig& config);

}  // namespace arm
