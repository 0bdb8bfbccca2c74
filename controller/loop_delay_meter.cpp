#include "loop_delay_meter.hpp"

#include <algorithm>
#include <limits>

namespace arm {

namespace {
size_t slotOf(int64_t command_seq) {
  return static_cast<size_t>(command_seq % LoopDelayMeter::kCapacity);
}
}  // namespace

void LoopDelayMeter::sent(int64_t command_seq, int64_t state_seq) noexcept {
  if (command_seq < 0) return;
  entries_[slotOf(command_seq)] = {command_seq, state_seq};
}

int LoopDelayMeter::delayTicks(int64_t state_seq, int64_t applied_command_seq) const noexcept {
  if (applied_command_seq < 0) return -1;
  const Entry& entry = entries_[slotOf(applied_command_seq)];
  if (entry.command_seq != applied_command_seq || state_seq <= entry.state_seq) return -1;
  const int64_t delay = state_seq - entry.state_seq - 1;
  return static_cast<int>(std::min<int64_t>(delay, std::numeric_limits<int>::max()));
}

}  // namespace arm
