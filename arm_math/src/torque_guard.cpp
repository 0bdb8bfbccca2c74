#include "arm_math/torque_guard.hpp"

#include <algorithm>
#include <cmath>

namespace arm {

GuardedTorque guardTorque(const JointVector& requested_Nm, const JointVector& torque_limit_Nm, const JointLimits& limits,
                          const JointVector& q, const JointVector& w, LimitPolicy policy) {
  GuardedTorque out;
  for (int i = 0; i < kNumJoints; ++i) {
    if (!std::isfinite(requested_Nm[i])) {  // inf - inf from a hostile but finite command: nothing to apply
      out.torque_Nm[i] = 0.0;
      out.limited = true;
      continue;
    }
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
  // What the drive would be told: its feed-forward within the limit and its reference inside the joint's limits;
  // then what that asks for now.
  ActuatorCommand c = requested;
  for (int i = 0; i < kNumJoints; ++i) {
    if (!c.hasImpedance(i)) continue;
    c.torque_Nm[i] = std::clamp(c.torque_Nm[i], -torque_limit_Nm[i], torque_limit_Nm[i]);
    c.position_ref_rad[i] = std::clamp(c.position_ref_rad[i], limits.min_rad[i], limits.max_rad[i]);
  }
  const JointVector effort = c.effortAt(q, w);
  const GuardedTorque g = guardTorque(effort, torque_limit_Nm, limits, q, w, policy);
  GuardedCommand out{c, g.clamped, g.limited, g.refused};
  for (int i = 0; i < kNumJoints; ++i) {
    ActuatorCommand& o = out.command;
    if (g.refused || !c.hasImpedance(i) || g.torque_Nm[i] == effort[i]) {
      if (g.refused || !c.hasImpedance(i)) o.setPureTorque(i, g.torque_Nm[i]);
      continue;
    }
    if (g.torque_Nm[i] == 0.0) {  // a clamp never gives 0 from a nonzero effort: it would push past a limit
      o.setPureTorque(i, 0.0);     // cut, its impedance dropped
      continue;
    }
    // Beyond the torque limit: the stiffness and damping scaled down so that the effort now is the limit. The drive
    // keeps closing its loop on fresh state, softer for this tick.
    const double feedback = effort[i] - c.torque_Nm[i];
    const double scale = std::clamp((g.torque_Nm[i] - c.torque_Nm[i]) / feedback, 0.0, 1.0);
    o.stiffness_Nm_rad[i] *= scale;
    o.damping_Nm_s_rad[i] *= scale;
  }
  return out;
}

}  // namespace arm
