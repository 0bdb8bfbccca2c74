#include "hostile_messages.hpp"

#include <arm/joint_target_t.hpp>
#include <arm/pose_target_t.hpp>

#include <limits>

#include "arm_lcm/message_checks.hpp"
#include "arm_lcm/message_conversions.hpp"

namespace arm::test {
namespace {

// The LCM encoding: an 8-byte fingerprint, then utime, seq and the third int64 at 8, 16 and 24,
// num_joints at 32, the arrays from 36.
constexpr size_t kCountOffset = 32;
constexpr size_t kArraysOffset = 36;

std::vector<size_t> offsetsOutsideSeqs(size_t size) {
  std::vector<size_t> out;
  for (size_t i = 0; i < 8; ++i) out.push_back(i);                          // fingerprint
  for (size_t i = kCountOffset; i < kArraysOffset; ++i) out.push_back(i);   // num_joints
  for (size_t i = kArraysOffset; i < size; i += 8) out.push_back(i);        // the top byte of each double
  return out;
}

}  // namespace

std::vector<Bytes> malformedVariants(const Bytes& valid, const std::vector<size_t>& corruptible, std::mt19937& rng) {
  std::vector<Bytes> out;
  std::uniform_int_distribution<int> byte(0, 255);
  for (int n = 0; n < 8; ++n) {
    Bytes random(static_cast<size_t>(1 + n * 13));
    for (auto& b : random) b = static_cast<uint8_t>(byte(rng));
    out.push_back(random);
  }
  out.emplace_back();
  out.emplace_back(valid.begin(), valid.begin() + static_cast<std::ptrdiff_t>(valid.size() / 2));
  Bytes longer = valid;
  longer.push_back(0);
  out.push_back(longer);
  if (valid.size() > kArraysOffset) {
    Bytes huge = valid;  // num_joints = 1e9: a decoder that trusts it allocates gigabytes
    const uint32_t count = 1'000'000'000u;
    for (int i = 0; i < 4; ++i) huge[kCountOffset + static_cast<size_t>(i)] = static_cast<uint8_t>(count >> (24 - 8 * i));
    out.push_back(huge);
  }
  for (const size_t offset : corruptible) {
    if (offset >= valid.size()) continue;
    Bytes corrupted = valid;
    corrupted[offset] = static_cast<uint8_t>(corrupted[offset] ^ (1 + byte(rng) % 255));
    out.push_back(corrupted);
  }
  return out;
}

arm::joint_command_t outOfRangeCommand() {
  arm::joint_command_t c;
  c.utime = 1;
  c.seq = -1;
  c.state_seq = -1;
  sizeForTheArm(c);
  c.torque = {1.0, -1.0, 0.5};
  return c;
}

arm::joint_command_t nanCommand() {
  arm::joint_command_t c = forgedCommand(0, 0);
  c.torque[1] = std::numeric_limits<double>::quiet_NaN();
  return c;
}

arm::joint_command_t wrongSizeCommand() {
  arm::joint_command_t c = forgedCommand(0, 0);
  sizeForJoints(c, 2);
  return c;
}

arm::joint_command_t forgedCommand(int64_t seq, int64_t state_seq) {
  arm::joint_command_t c;
  c.utime = 1;
  c.seq = seq;
  c.state_seq = state_seq;
  sizeForTheArm(c);
  return c;
}

arm::joint_state_t nanState(const arm::joint_state_t& newest) {
  arm::joint_state_t s = newest;
  s.velocity[1] = std::numeric_limits<double>::quiet_NaN();
  return s;
}

arm::joint_state_t wrongSizeState(const arm::joint_state_t& newest) {
  arm::joint_state_t s = newest;
  s.num_joints = 2;
  s.position.resize(2);
  s.velocity.resize(2);
  s.torque.resize(2);
  return s;
}

arm::joint_state_t negativeSeqState(const arm::joint_state_t& newest) {
  arm::joint_state_t s = newest;
  s.seq = -7;
  return s;
}

arm::joint_state_t olderState(const arm::joint_state_t& newest, int64_t back) {
  arm::joint_state_t s = newest;
  s.seq = newest.seq - back;
  s.utime = newest.utime - back * 1000;
  return s;
}

std::vector<size_t> commandCorruptibleOffsets() { return offsetsOutsideSeqs(kArraysOffset + 3 * 8); }
std::vector<size_t> stateCorruptibleOffsets() { return offsetsOutsideSeqs(kArraysOffset + 9 * 8); }

std::vector<std::pair<std::string, Bytes>> garbageOnEveryChannel(const Channels& channels, std::mt19937& rng) {
  std::vector<std::pair<std::string, Bytes>> out;
  const auto add = [&](const std::string& channel, const Bytes& bytes) { out.emplace_back(channel, bytes); };
  const auto addMalformed = [&](const std::string& channel, const Bytes& valid, const std::vector<size_t>& offsets) {
    for (auto& b : malformedVariants(valid, offsets, rng)) add(channel, b);
  };
  const Bytes out_of_range = encode(outOfRangeCommand());
  add(channels.command, out_of_range);
  add(channels.command, encode(nanCommand()));
  add(channels.command, encode(wrongSizeCommand()));
  addMalformed(channels.command, out_of_range, commandCorruptibleOffsets());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  arm::pose_target_t pose;
  pose.utime = 1;
  pose.x = pose.y = pose.alpha = nan;
  pose.elbow = 9;
  const Bytes pose_bytes = encode(pose);
  add(channels.pose_target, pose_bytes);
  addMalformed(channels.pose_target, pose_bytes, {0, 3, 7, 40});
  arm::joint_target_t joints;
  joints.utime = 1;
  joints.num_joints = 3;
  joints.position = {nan, nan, nan};
  const Bytes joint_bytes = encode(joints);
  add(channels.joint_target, joint_bytes);
  joints.num_joints = 2;
  joints.position = {0.1, 0.2};
  add(channels.joint_target, encode(joints));
  addMalformed(channels.joint_target, joint_bytes, {0, 5, 16, 17, 18, 19});
  const Bytes status_like(200, 0x41);
  for (const auto* channel : {&channels.controller_status, &channels.plant_status, &channels.bridge_status}) {
    addMalformed(*channel, status_like, {});
  }
  return out;
}

std::vector<Bytes> garbageStates(const arm::joint_state_t& newest, std::mt19937& rng) {
  std::vector<Bytes> out;
  out.push_back(encode(nanState(newest)));
  out.push_back(encode(wrongSizeState(newest)));
  const Bytes negative = encode(negativeSeqState(newest));
  out.push_back(negative);
  out.push_back(encode(olderState(newest, 2)));
  out.push_back(encode(olderState(newest, 5)));  // the same sample again: repeated by a replay
  out.push_back(encode(olderState(newest, 5)));
  for (auto& b : malformedVariants(negative, stateCorruptibleOffsets(), rng)) out.push_back(b);
  return out;
}

}  // namespace arm::test
