#pragma once
// What a broken or hostile sender puts on the arm's channels: bytes that decode as nothing, and
// well-formed messages whose content is unfit (NaN, a wrong or huge num_joints, a negative seq, an old
// seq and utime). None of them may look like a second controller or a second plant.
#include <arm/joint_command_t.hpp>
#include <arm/joint_state_t.hpp>

#include "arm_lcm/channels.hpp"

#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace arm::test {

using Bytes = std::vector<uint8_t>;

template <class Message>
Bytes encode(const Message& m) {
  Bytes bytes(static_cast<size_t>(m.getEncodedSize()));
  m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

// Random bytes, empty, truncated, one byte too many, a num_joints of a billion with the bytes of three
// joints, and single bytes of `valid` overwritten at `corruptible` offsets.
std::vector<Bytes> malformedVariants(const Bytes& valid, const std::vector<size_t>& corruptible, std::mt19937& rng);

// A command no plant may apply: seq and state_seq negative, whatever else is changed in it.
arm::joint_command_t outOfRangeCommand();
// Commands in range but unfit: NaN torque, or num_joints 2.
arm::joint_command_t nanCommand();
arm::joint_command_t wrongSizeCommand();
// A well-formed command of a second controller answering state `state_seq`.
arm::joint_command_t forgedCommand(int64_t seq, int64_t state_seq);

// Kinds of hostile ARM_STATE built from a real one (`newest`): NaN and num_joints 2 with the newest seq
// and utime (what a resend carries), a negative seq, and a replay `back` ticks older in both seq and
// utime, which is no plant's resend of its newest state.
arm::joint_state_t nanState(const arm::joint_state_t& newest);
arm::joint_state_t wrongSizeState(const arm::joint_state_t& newest);
arm::joint_state_t negativeSeqState(const arm::joint_state_t& newest);
arm::joint_state_t olderState(const arm::joint_state_t& newest, int64_t back);

// Byte offsets that never make a negative seq valid: not the seq fields.
std::vector<size_t> commandCorruptibleOffsets();
std::vector<size_t> stateCorruptibleOffsets();

// A flood's fixed part, (channel, bytes): unfit and malformed commands, targets no controller may accept
// however one byte of them is changed, and status-channel bytes that decode as nothing (a forged status
// would fool the test itself).
std::vector<std::pair<std::string, Bytes>> garbageOnEveryChannel(const Channels& channels, std::mt19937& rng);
// A flood's ARM_STATE part, from the real plant's newest state: unfit, replayed and malformed states.
std::vector<Bytes> garbageStates(const arm::joint_state_t& newest, std::mt19937& rng);

}  // namespace arm::test
