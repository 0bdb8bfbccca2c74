// Message checks: WireLayout and decodeChecked against lcm-gen's own encoder, every field round-tripped, and a
// warm message decoded without allocating.
#include "arm_lcm/message_checks.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <string>

#include "message_checks_test_support.hpp"

namespace arm {
namespace {

template <class Message>
void expectLayoutMatches(const Message& original) {
  using Layout = WireLayout<Message>;
  SCOPED_TRACE(std::string(Message::getTypeName()) + " with num_joints " + std::to_string(original.num_joints));
  const Bytes bytes = encode(original);
  ASSERT_EQ(bytes.size(), Layout::kCountOffset + 4 + static_cast<size_t>(original.num_joints) * Layout::kBytesPerJoint +
                              Layout::kTrailingBytes + kAuthWireBytes);
  EXPECT_EQ(readBe32(bytes, Layout::kCountOffset), original.num_joints);

  Message decoded;
  EXPECT_TRUE(decodeChecked(decoded, bytes.data(), bytes.size()));
  EXPECT_EQ(decoded.num_joints, original.num_joints);
  EXPECT_EQ(decoded.utime, original.utime);

  // Exactly these bytes: every shorter prefix and every longer buffer is refused.
  for (size_t size = 0; size < bytes.size(); ++size) {
    Message m;
    EXPECT_FALSE(decodeChecked(m, bytes.data(), size)) << "accepted a prefix of " << size << " bytes";
  }
  for (size_t extra = 1; extra <= 2 * Layout::kBytesPerJoint; ++extra) {
    Bytes longer = bytes;
    longer.resize(bytes.size() + extra, 0);
    Message m;
    EXPECT_FALSE(decodeChecked(m, longer.data(), longer.size())) << "accepted " << extra << " extra bytes";
  }
}

TEST(WireLayout, MatchesLcmGenForJointState) {
  for (int n : {0, 3, 5}) expectLayoutMatches(makeState(n));
}

TEST(WireLayout, MatchesLcmGenForJointCommand) {
  for (int n : {0, 3, 5}) expectLayoutMatches(makeCommand(n));
}

TEST(WireLayout, MatchesLcmGenForJointTarget) {
  for (int n : {0, 3, 5}) expectLayoutMatches(makeJointTarget(n));
}

TEST(DecodeChecked, RoundTripsEveryField) {
  const arm::joint_state_t s = makeState(3);
  arm::joint_state_t ds;
  const Bytes sb = encode(s);
  ASSERT_TRUE(decodeChecked(ds, sb.data(), sb.size()));
  EXPECT_EQ(ds.seq, s.seq);
  EXPECT_EQ(ds.command_seq, s.command_seq);
  EXPECT_EQ(ds.position, s.position);
  EXPECT_EQ(ds.velocity, s.velocity);
  EXPECT_EQ(ds.torque, s.torque);
  EXPECT_EQ(ds.reflex_hold, s.reflex_hold);

  const arm::joint_command_t c = makeCommand(3);
  arm::joint_command_t dc;
  const Bytes cb = encode(c);
  ASSERT_TRUE(decodeChecked(dc, cb.data(), cb.size()));
  EXPECT_EQ(dc.seq, c.seq);
  EXPECT_EQ(dc.state_seq, c.state_seq);
  EXPECT_EQ(dc.torque, c.torque);
  EXPECT_EQ(dc.position_ref, c.position_ref);
  EXPECT_EQ(dc.velocity_ref, c.velocity_ref);
  EXPECT_EQ(dc.stiffness, c.stiffness);
  EXPECT_EQ(dc.damping, c.damping);

  const arm::joint_target_t t = makeJointTarget(3);
  arm::joint_target_t dt;
  const Bytes tb = encode(t);
  ASSERT_TRUE(decodeChecked(dt, tb.data(), tb.size()));
  EXPECT_EQ(dt.position, t.position);

  const arm::pose_target_t p = makePoseTarget();
  arm::pose_target_t dp;
  const Bytes pb = encode(p);
  ASSERT_TRUE(decodeChecked(dp, pb.data(), pb.size()));
  EXPECT_EQ(dp.utime, p.utime);
  EXPECT_EQ(dp.x, p.x);
  EXPECT_EQ(dp.y, p.y);
  EXPECT_EQ(dp.alpha, p.alpha);
  EXPECT_EQ(dp.elbow, p.elbow);
}

TEST(DecodeChecked, WarmMessageDecodesWithoutAllocating) {
  arm::joint_state_t warm;
  const Bytes first = encode(makeState(3));
  ASSERT_TRUE(decodeChecked(warm, first.data(), first.size()));
  arm::joint_state_t next_state = makeState(3);
  next_state.seq += 1;
  next_state.position[1] = -2.0;
  const Bytes next = encode(next_state);
  int64_t allocations = -1;
  bool ok = false;
  {
    CountAllocations probe;
    ok = decodeChecked(warm, next.data(), next.size());
    allocations = probe.count();
  }
  EXPECT_TRUE(ok);
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(warm.seq, next_state.seq);
  EXPECT_EQ(warm.position[1], -2.0);
}

}  // namespace
}  // namespace arm
