// The bridge's own reflex in the node (own_hold.hpp): the drives' own position hold, when the commands come too late.
#include <spdlog/spdlog.h>

#include "bridge_node.hpp"

namespace arm {

int64_t BridgeNode::answeredStateSeq(int64_t now_ns) const {
  const bool applies = arming_.state() == BridgeState::Armed && gate_.tickAction() == GateAction::Apply &&
                       command_applied_.armed() && !command_applied_.expired(now_ns);
  if (!applies) return -1;
  // Held, the answers accepted are what is watched for coming on time; else the one the drives last got (on drives
  // that only answer, a command accepted goes out with the next round).
  return own_hold_.holding() ? command_state_seq_ : sent_state_seq_;
}

void BridgeNode::sendHold(int64_t now_ns) {
  sendCommand(now_ns, gate_.clamp(own_hold_.command(), axes_.positions_rad(), axes_.velocities_rad_s()), -1);
  last_round_ns_ = now_ns;
  command_unsent_ = false;
}

void BridgeNode::watchLoop(int64_t state_seq, int64_t now_ns) {
  const LoopWatch& watch = own_hold_.watch();
  const LoopDelayConfig& c = watch.config();
  switch (own_hold_.onState(state_seq, answeredStateSeq(now_ns), axes_.positions_rad())) {
    case OwnHold::Change::None: return;
    case OwnHold::Change::Started:
      sendHold(now_ns);
      // Within the log's own buffer (250 bytes): it allocates nothing.
      spdlog::error("bridge reflex loop_delay: {} of {} states on commands more than {} ticks late (limit {}): every "
                    "drive holds its own position, gravity fed forward, until {} states come on time",
                    watch.lateAtTrip(), c.window_ticks, c.worst_case_delay_ticks, c.late_or_lost_limit, c.window_ticks);
      break;
    case OwnHold::Change::Released:
      spdlog::info("bridge: the commands came on time for {} states: the drives' own hold lets go, commands apply "
                   "again", c.window_ticks);
      break;
  }
  publishStatus(now_ns);
}

}  // namespace arm
