// Message checks: hostile bytes (joint counts, more than 64 joints, wrong fingerprints, empty and wrong-sized
// buffers) are refused quietly, without throwing or a huge allocation.
#include "arm_lcm/message_checks.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>

#include "message_checks_test_support.hpp"

namespace arm {
namespace {

template <class Message>
void expectRejectedQuietly(const Bytes& bytes, const char* what) {
  SCOPED_TRACE(std::string(Message::getTypeName()) + ": " + what);
  Message m;
  bool ok = true;
  size_t largest = 0;
  {
    CountAllocations probe;
    EXPECT_NO_THROW(ok = decodeChecked(m, bytes.data(), bytes.size()));
    largest = probe.largest();
  }
  EXPECT_FALSE(ok);
  EXPECT_LT(largest, kHugeAllocation);
}

template <class Message>
void expectHostileCountsRejected(const Message& valid) {
  using Layout = WireLayout<Message>;
  const Bytes bytes = encode(valid);
  for (const int32_t count : {std::numeric_limits<int32_t>::max(), -1, std::numeric_limits<int32_t>::min(),
                              1 << 24, 65, 4, 2}) {
    Bytes hostile = bytes;
    writeBe32(hostile, Layout::kCountOffset, count);
    expectRejectedQuietly<Message>(hostile, ("num_joints " + std::to_string(count)).c_str());
  }
  Bytes truncated(bytes.begin(), bytes.end() - 1);
  expectRejectedQuietly<Message>(truncated, "one byte short");
  Bytes longer = bytes;
  longer.push_back(0);
  expectRejectedQuietly<Message>(longer, "one extra byte");
}

TEST(DecodeChecked, RejectsHostileJointCounts) {
  expectHostileCountsRejected(makeState(3));
  expectHostileCountsRejected(makeCommand(3));
  expectHostileCountsRejected(makeJointTarget(3));
}

TEST(DecodeChecked, RejectsMoreThan64JointsEvenWhenTheBytesArePresent) {
  const Bytes bytes = encode(makeJointTarget(65));
  expectRejectedQuietly<arm::joint_target_t>(bytes, "65 joints");
  const Bytes ok = encode(makeJointTarget(64));
  arm::joint_target_t m;
  EXPECT_TRUE(decodeChecked(m, ok.data(), ok.size()));
}

TEST(DecodeChecked, RejectsAWrongFingerprint) {
  // A joint_command_t with no joints, and one byte more, is exactly as long as a joint_state_t with none (whose
  // reflex_hold follows the arrays): only the fingerprint tells them apart.
  Bytes command = encode(makeCommand(0));
  command.push_back(0);
  ASSERT_EQ(command.size(), encode(makeState(0)).size());
  expectRejectedQuietly<arm::joint_state_t>(command, "a joint_command_t");
  // The other way round, and a state whose fingerprint was replaced by the command's.
  const Bytes state0 = encode(makeState(0));
  expectRejectedQuietly<arm::joint_command_t>(state0, "a joint_state_t");
  Bytes state = encode(makeState(3));
  writeBe64(state, 0, arm::joint_command_t::getHash());
  expectRejectedQuietly<arm::joint_state_t>(state, "state bytes with the command fingerprint");
  // One flipped bit in the fingerprint.
  for (size_t bit = 0; bit < 64; bit += 9) {
    Bytes flipped = encode(makeState(3));
    flipped[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
    expectRejectedQuietly<arm::joint_state_t>(flipped, "fingerprint bit flipped");
  }
  Bytes pose = encode(makePoseTarget());
  pose[3] ^= 0x40;
  expectRejectedQuietly<arm::pose_target_t>(pose, "pose fingerprint bit flipped");
  const Bytes joint_target = encode(makeJointTarget(3));
  expectRejectedQuietly<arm::pose_target_t>(joint_target, "a joint_target_t as a pose");
}

TEST(DecodeChecked, RejectsAnEmptyBuffer) {
  arm::joint_state_t s;
  arm::joint_command_t c;
  arm::joint_target_t t;
  arm::pose_target_t p;
  EXPECT_FALSE(decodeChecked(s, nullptr, 0));
  EXPECT_FALSE(decodeChecked(c, nullptr, 0));
  EXPECT_FALSE(decodeChecked(t, nullptr, 0));
  EXPECT_FALSE(decodeChecked(p, nullptr, 0));
  const uint8_t one = 0;
  EXPECT_FALSE(decodeChecked(s, &one, 1));
  EXPECT_FALSE(decodeChecked(p, &one, 1));
}

TEST(DecodeChecked, PoseTargetNeedsExactlyItsSize) {
  const Bytes bytes = encode(makePoseTarget());
  for (size_t size = 0; size < bytes.size(); ++size) {
    arm::pose_target_t m;
    EXPECT_FALSE(decodeChecked(m, bytes.data(), size)) << size;
  }
  Bytes longer = bytes;
  longer.push_back(0);
  expectRejectedQuietly<arm::pose_target_t>(longer, "one extra byte");
}

}  // namespace
}  // namespace arm
