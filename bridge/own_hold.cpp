#include "own_hold.hpp"

#include "arm_math/drive_hold.hpp"
#include "fallback_check.hpp"

namespace arm {

OwnHold::OwnHold(const SystemConfig& config)
    : watch_(peerLoopWatch(config)),
      model_(makeDynamicsModel(config.dynamics)),
      gains_(holdGains(config.controller.reflexes.reaction)) {}

OwnHold::Change OwnHold::onState(int64_t state_seq, int64_t answered_seq, const JointVector& q) noexcept {
  const bool was = watch_.holding();
  const bool now = watch_.tick(state_seq, answered_seq);
  if (now == was) return Change::None;
  if (!now) return Change::Released;
  hold_ = positionHold(*model_, q, gains_);  // where the arm is when the loop is found wanting
  return Change::Started;
}

void OwnHold::reset() noexcept { watch_.reset(); }

}  // namespace arm
