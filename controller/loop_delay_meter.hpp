#pragma once
// The loop's delay as the controller measures it on its side, for the loop_delay reflex: each command it sends
// answers a state (joint_command_t.state_seq), and each state names the last command the plant or bridge applied
// (joint_state_t.command_seq). A state n that shows the command answering state s has a delay of n - s - 1 ticks:
// 0 when every command is applied within the tick of its state, as the stability check's worst_case_delay_ticks
// counts. Fixed-size: no allocation, no exception.
#include <array>
#include <cstdint>

namespace arm {

class LoopDelayMeter {
 public:
  // Commands remembered: a delay longer than this many commands reads as unknown.
  static constexpr int kCapacity = 64;

  // The controller sent command `command_seq` in answer to state `state_seq`.
  void sent(int64_t command_seq, int64_t state_seq) noexcept;
  // The delay of state `state_seq` that names `applied_command_seq`; -1 when unknown (no command applied yet,
  // or one this meter did not send or has forgotten).
  int delayTicks(int64_t state_seq, int64_t applied_command_seq) const noexcept;
  void reset() noexcept { entries_ = {}; }

 private:
  struct Entry {
    int64_t command_seq = -1;
    int64_t state_seq = -1;
  };
  std::array<Entry, kCapacity> entries_{};
};

}  // namespace arm
