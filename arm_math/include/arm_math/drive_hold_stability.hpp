#pragma once
// Stability of one joint held by its drive's own impedance while the host adds a delayed feed-forward (the
// reflexes' fallback: controller/reflex_reaction.hpp). Linearised about the hold point, per joint:
//   J q'' = -K q - D q' - G q - b q'  +  G q(t - d T) + b q'(t - d T)
// The drive closes K and D on its fresh state, continuously; the arm's gravity (stiffness G, of either sign: a link
// above or below its pivot) and viscous friction b act at once; the host compensates them from a state d ticks old,
// held over each tick. Exact in discrete time at the host's period: the continuous part is integrated over one
// period, and the delay line is part of the state. For start-up checks: it allocates.
namespace arm {

struct DriveHoldLoop {
  double inertia_kg_m2 = 1.0;        // J, the lightest the joint gets
  double stiffness_Nm_rad = 0.0;     // K, drive side; 0 while only damping
  double damping_Nm_s_rad = 0.0;     // D, drive side
  double gravity_Nm_rad = 0.0;       // G, the slope of the joint's gravity torque (signed)
  double friction_Nm_s_rad = 0.0;    // b, compensated from the delayed velocity; 0 when not compensated
  double period_s = 0.001;
  int delay_ticks = 0;
};

// The largest modulus of the closed loop's poles, leaving out the one at z = 1 that a loop without stiffness keeps
// (where the arm rests is free): below 1 is stable.
double spectralRadius(const DriveHoldLoop& loop);
inline bool isStable(const DriveHoldLoop& loop) { return spectralRadius(loop) < 1.0; }

}  // namespace arm
