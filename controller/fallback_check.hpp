#pragma once
// The start-up check of the reflexes' fallback (the hold and the float of reflex_reaction.hpp): on every joint, at
// the lightest and heaviest the joint gets, with the gravity slope of either sign that the arm reaches and with
// friction compensated or not, the drive-side damping and hold must stay stable with
// controller.reflexes.fallback_delay_ticks of host delay (arm_math/drive_hold_stability.hpp). The fallback takes
// over when the main law's delay is exceeded, so it must bear much more.
#include <array>
#include <string>

#include "arm_config/config.hpp"

namespace arm {

struct FallbackCheck {
  int joint = 0;                  // 0-based
  double worst_radius = 0.0;      // the largest pole modulus over the cases
  int delay_ticks = 0;
  bool stable() const { return worst_radius < 1.0; }
};

std::array<FallbackCheck, kNumJoints> checkFallback(const SystemConfig& config);

// Throws ConfigError naming the joint and what to change, unless controller.allow_unstable; returns a line for the
// log either way.
std::string enforceStableFallback(const SystemConfig& config);

// The largest loop delay, in ticks (at least controller.worst_case_delay_ticks, at most 50), with which every
// joint's velocity loop is still stable: a state later than that is late for the loop_delay reflex.
int toleratedDelayTicks(const SystemConfig& config);

// How the plant and the bridge judge the loop on their own evidence (arm_safety/loop_watch.hpp): late beyond the same
// delay as the controller's loop_delay (toleratedDelayTicks), with its window and limit.
LoopDelayConfig peerLoopWatch(const SystemConfig& config);

}  // namespace arm
