#pragma once
// Stability of one joint's velocity loop in discrete time, with the loop delayed by whole ticks:
//   w(k+1) = pole w(k) + plant_gain u(k - delay),   u(k) = kp e(k) + ki I(k),   I(k) = I(k-1) + dT e(k)
// with e = w_ref - w. Its characteristic polynomial is
//   z^delay (z - pole)(z - 1) + plant_gain (kp (z - 1) + ki dT z),
// and the loop is stable when every root lies inside the unit circle. The loop gain K = kp plant_gain;
// for a pure P loop on an integrator the limit is 2 without delay, 1 with one tick, 0.618 with two.
// For start-up checks: it allocates.
namespace arm {

struct VelocityLoop {
  double plant_gain = 0.0;  // change of w in one tick per unit of u: dT / inertia, or dT in acceleration units
  double plant_pole = 1.0;  // 1 - dT damping / inertia; 1 for a pure integrator
  double kp = 0.0;
  double ki = 0.0;
  double period_s = 0.001;
  int delay_ticks = 0;

  double loopGain() const { return kp * plant_gain; }
};

// The largest modulus of the closed loop's poles: below 1 is stable.
double spectralRadius(const VelocityLoop& loop);
inline bool isStable(const VelocityLoop& loop) { return spectralRadius(loop) < 1.0; }
// The loop gain at which the loop turns unstable, with kp and ki scaled together (ki / kp kept).
double loopGainLimit(const VelocityLoop& loop);

}  // namespace arm
