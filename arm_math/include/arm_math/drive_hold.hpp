#pragma once
// A hold that the drives close themselves, at their own rate, whatever the host does: the reflexes' fallback in the
// controller, and the bridge's own hold when the host's loop cannot be trusted. Its gains are per unit of the model's
// inertia on each joint where the hold starts: damping D = M_ii x damping_per_s (a joint's speed decays over
// 1 / damping_per_s), stiffness K = M_ii x frequency_rad_s^2. With damping_per_s = 2 x frequency_rad_s each joint is
// critically damped. Nothing here allocates or throws.
#include "arm_math/actuator_command.hpp"
#include "arm_math/dynamics_model.hpp"

namespace arm {

struct DriveHoldGains {
  double damping_per_s = 40.0;
  double frequency_rad_s = 20.0;
};

// The damping, and the stiffness when `stiff` (zero otherwise), at the model's inertia at q. Returns the inertia used.
JointVector setHoldGains(ActuatorCommand& command, const DynamicsModel& model, const JointVector& q,
                         const DriveHoldGains& gains, bool stiff) noexcept;

// A position hold at q: the stiffness and damping above around q at rest, and the model's gravity at q as the
// feed-forward, so that the arm does not sag while gravity loads it.
ActuatorCommand positionHold(const DynamicsModel& model, const JointVector& q, const DriveHoldGains& gains) noexcept;

}  // namespace arm
