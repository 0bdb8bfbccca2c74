#include "arm_math/torque_guard.hpp"

#include <algorithm>

namespace arm {

GuardedTorque guardTorque(const JointVector& requested_Nm, const JointVector& torque_limit_Nm, const JointLimits& limits,
                          const JointVector& q, const JointVector& w, LimitPolicy policy) {
  GuardedTorque out;
  for (int i = 0; i < kNumJoints; ++i) {
    double t = std::clamp(requested_Nm[i], -torque_limit_Nm[i], torque_limit_Nm[i]);
    out.clamped = out.clamped || t != requested_Nm[i];
    const bool pushes_up = t > 0.0 && (q[i] >= limits.max_rad[i] || w[i] >= limits.velocity_max_rad_s[i]);
    const bool pushes_down = t < 0.0 && (q[i] <= limits.min_rad[i] || w[i] <= -limits.velocity_max_rad_s[i]);
    if (pushes_up || pushes_down) {
      t = 0.0;
      out.limited = true;
    }
    out.torque_Nm[i] = t;
  }
  if (policy == LimitPolicy::Refuse && (out.clamped || out.limited)) {
    out.torque_Nm.setZero();
    out.refused = true;
  }
  return out;
}

GuardedCommand guardCommand(const ActuatorCommand& requested, const JointVector& torque_limit_Nm,
                            const JointLimits& limits, const JointVector& q, const JointVector& w, LimitPolicy policy) {
  const JointVector effort = requested.effortAt(q, w);
  const GuardedTorque g = guardTorque(effort, torque_limit_Nm, limits, q, w, policy);
  GuardedCommand out{requested, g.clamped, g.limited, g.refused};
  ActuatorCommand& c = out.command;
  for (int i = 0; i < kNumJoints; ++i) {
    if (g.refused || !requested.hasImpedance(i)) {
      c.setPureTorque(i, g.torque_Nm[i]);
      continue;
    }
    if (g.torque_Nm[i] != std::clamp(effort[i], -torque_limit_Nm[i], torque_limit_Nm[i])) {
      c.setPureTorque(i, g.torque_Nm[i]);  // cut by an angle or velocity limit
      continue;
    }
    c.torque_Nm[i] = std::clamp(c.torque_Nm[i], -torque_limit_Nm[i], torque_limit_Nm[i]);
    c.position_ref_rad[i] = std::clamp(c.position_ref_rad[i], limits.min_rad[i], limits.max_rad[i]);
  }
  return out;
}

}  // namespace arm
