#pragma once
// [controller.reflexes]: what the supervision trips at and how the arm reacts (docs/safety.md, "Reflexes").
#include "reflex_reaction.hpp"
#include "reflexes.hpp"

namespace arm {

struct ReflexSettings {
  // The thresholds. Its period, joint limits and worst-case delay are the controller's own, set where it starts.
  ReflexSupervisor::Config supervision;
  ReactionConfig reaction;
  // The fallback (hold, float) must be stable with this many ticks of host delay, or the controller refuses to
  // start: it is what takes over when the main law's delay is exceeded.
  int fallback_delay_ticks = 10;
};

}  // namespace arm
