// Message checks: WireLayout against lcm-gen's own encoder, hostile bytes, and the content checks.
#include "arm_runtime/message_checks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>
#include <type_traits>
#include <string>
#include <vector>

#include "allocation_counter.hpp"

namespace arm {
namespace {

using test::CountAllocations;

constexpr size_t kHugeAllocation = 1 << 20;  // 1 MiB: no message of this project comes near it
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

using Bytes = std::vector<uint8_t>;

template <class Message>
Bytes encode(const Message& message) {
  const int size = message.getEncodedSize();
  Bytes bytes(static_cast<size_t>(size));
  EXPECT_EQ(message.encode(bytes.data(), 0, size), size);
  return bytes;
}

int32_t readBe32(const Bytes& bytes, size_t offset) {
  uint32_t v = 0;
  for (size_t i = 0; i < 4; ++i) v = v << 8 | bytes.at(offset + i);
  return static_cast<int32_t>(v);
}

void writeBe32(Bytes& bytes, size_t offset, int32_t value) {
  const auto v = static_cast<uint32_t>(value);
  for (size_t i = 0; i < 4; ++i) bytes.at(offset + i) = static_cast<uint8_t>(v >> (24 - 8 * i));
}

void writeBe64(Bytes& bytes, size_t offset, int64_t value) {
  const auto v = static_cast<uint64_t>(value);
  for (size_t i = 0; i < 8; ++i) bytes.at(offset + i) = static_cast<uint8_t>(v >> (56 - 8 * i));
}

std::vector<double> ramp(int n, double start) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(start + 0.25 * i);
  return v;
}

// Fixed fields with bit patterns that differ in every 4-byte window, so a wrong count offset shows.
arm::joint_state_t makeState(int n) {
  arm::joint_state_t m;
  m.utime = 1'700'000'000'123'456;
  m.seq = 0x1122334455667788;
  m.command_seq = -0x0123456789ABCDEF;
  m.num_joints = n;
  m.position = ramp(n, 0.5);
  m.velocity = ramp(n, -1.5);
  m.torque = ramp(n, 7.0);
  return m;
}

arm::joint_command_t makeCommand(int n) {
  arm::joint_command_t m;
  m.utime = 1'700'000'000'654'321;
  m.seq = 0x0A0B0C0D0E0F1011;
  m.state_seq = -0x7EDCBA9876543210;
  m.num_joints = n;
  m.torque = ramp(n, -3.0);
  return m;
}

arm::joint_target_t makeJointTarget(int n) {
  arm::joint_target_t m;
  m.utime = 0x0102030405060708;
  m.num_joints = n;
  m.position = ramp(n, 0.1);
  return m;
}

arm::pose_target_t makePoseTarget() {
  arm::pose_target_t m;
  m.utime = 42;
  m.x = 0.3;
  m.y = 0.1;
  m.alpha = 0.5;
  m.elbow = arm::pose_target_t::ELBOW_DOWN;
  return m;
}

// ---------------------------------------------------------------------------------------------
// WireLayout against lcm-gen's encoder

template <class Message>
void expectLayoutMatches(const Message& original) {
  using Layout = WireLayout<Message>;
  SCOPED_TRACE(std::string(Message::getTypeName()) + " with num_joints " + std::to_string(original.num_joints));
  const Bytes bytes = encode(original);
  ASSERT_EQ(bytes.size(), Layout::kCountOffset + 4 + static_cast<size_t>(original.num_joints) * Layout::kBytesPerJoint);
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

  const arm::joint_command_t c = makeCommand(3);
  arm::joint_command_t dc;
  const Bytes cb = encode(c);
  ASSERT_TRUE(decodeChecked(dc, cb.data(), cb.size()));
  EXPECT_EQ(dc.seq, c.seq);
  EXPECT_EQ(dc.state_seq, c.state_seq);
  EXPECT_EQ(dc.torque, c.torque);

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

// ---------------------------------------------------------------------------------------------
// Hostile input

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
  // A joint_command_t with no joints is exactly as long as a joint_state_t with none: only the
  // fingerprint tells them apart.
  const Bytes command = encode(makeCommand(0));
  ASSERT_EQ(command.size(), WireLayout<arm::joint_state_t>::kCountOffset + 4);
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

// What decodeChecked must answer for a buffer, worked out from the wire format alone.
template <class Message>
bool oracleAccepts(const Bytes& bytes) {
  using Layout = WireLayout<Message>;
  const size_t fixed = Layout::kCountOffset + 4;
  if (bytes.size() < fixed) return false;
  Bytes hash(8);
  writeBe64(hash, 0, Message::getHash());
  if (!std::equal(hash.begin(), hash.end(), bytes.begin())) return false;
  const int32_t count = readBe32(bytes, Layout::kCountOffset);
  return count >= 0 && count <= 64 && bytes.size() == fixed + static_cast<size_t>(count) * Layout::kBytesPerJoint;
}

template <>
bool oracleAccepts<arm::pose_target_t>(const Bytes& bytes) {
  if (bytes.size() != 8 + 8 + 3 * 8 + 1) return false;
  Bytes hash(8);
  writeBe64(hash, 0, arm::pose_target_t::getHash());
  return std::equal(hash.begin(), hash.end(), bytes.begin());
}

struct FuzzTally {
  int accepted = 0;
  int rejected = 0;
};

// A random mutation of a valid encoding, or plain random bytes.
template <class Message>
Bytes mutate(std::mt19937& rng, const Bytes& valid) {
  std::uniform_int_distribution<int> kind_of(0, 5);
  std::uniform_int_distribution<int> byte(0, 255);
  Bytes b = valid;
  switch (kind_of(rng)) {
    case 0: {  // random bytes of a random length
      b.resize(std::uniform_int_distribution<size_t>(0, 200)(rng));
      for (auto& x : b) x = static_cast<uint8_t>(byte(rng));
      break;
    }
    case 1:  // truncated
      b.resize(std::uniform_int_distribution<size_t>(0, b.size())(rng));
      break;
    case 2: {  // extended by random bytes
      const size_t extra = std::uniform_int_distribution<size_t>(0, 100)(rng);
      for (size_t i = 0; i < extra; ++i) b.push_back(static_cast<uint8_t>(byte(rng)));
      break;
    }
    case 3:  // random bytes flipped anywhere, including the fingerprint
      for (int i = std::uniform_int_distribution<int>(1, 4)(rng); i > 0 && !b.empty(); --i) {
        b[std::uniform_int_distribution<size_t>(0, b.size() - 1)(rng)] = static_cast<uint8_t>(byte(rng));
      }
      break;
    case 4:  // bytes flipped after the fingerprint only: the payload is garbage but typed
      for (int i = std::uniform_int_distribution<int>(1, 8)(rng); i > 0 && b.size() > 8; --i) {
        b[std::uniform_int_distribution<size_t>(8, b.size() - 1)(rng)] = static_cast<uint8_t>(byte(rng));
      }
      break;
    default:  // left valid
      break;
  }
  return b;
}

template <class Message, class Make>
FuzzTally fuzz(std::mt19937& rng, Make make, int cases) {
  FuzzTally tally;
  Message warm;  // reused, as the processes do
  for (int i = 0; i < cases; ++i) {
    const Bytes valid = encode(make(std::uniform_int_distribution<int>(0, 6)(rng)));
    const Bytes bytes = mutate<Message>(rng, valid);
    bool ok = false;
    size_t largest = 0;
    {
      CountAllocations probe;
      try {
        ok = decodeChecked(warm, bytes.data(), bytes.size());
      } catch (...) {
        ADD_FAILURE() << Message::getTypeName() << ": decodeChecked threw on case " << i;
      }
      largest = probe.largest();
    }
    EXPECT_LT(largest, kHugeAllocation) << "case " << i;
    const bool expected = oracleAccepts<Message>(bytes);
    EXPECT_EQ(ok, expected) << Message::getTypeName() << " case " << i << ", " << bytes.size() << " bytes";
    if (ok) {
      ++tally.accepted;
      if constexpr (!std::is_same_v<Message, arm::pose_target_t>) {
        EXPECT_EQ(warm.num_joints, readBe32(bytes, WireLayout<Message>::kCountOffset));
      }
      // Whatever was decoded passes or fails the checks without crashing.
      (void)check(warm);
    } else {
      ++tally.rejected;
    }
  }
  return tally;
}

TEST(DecodeChecked, RandomAndMutatedBytesNeverCrashAndMatchTheWireFormat) {
  std::mt19937 rng(20240611);
  constexpr int kCases = 5000;
  const FuzzTally s = fuzz<arm::joint_state_t>(rng, makeState, kCases);
  const FuzzTally c = fuzz<arm::joint_command_t>(rng, makeCommand, kCases);
  const FuzzTally t = fuzz<arm::joint_target_t>(rng, makeJointTarget, kCases);
  const FuzzTally p = fuzz<arm::pose_target_t>(rng, [](int) { return makePoseTarget(); }, kCases);
  // Both outcomes were exercised, so the comparison with the oracle meant something.
  for (const FuzzTally& tally : {s, c, t, p}) {
    EXPECT_GT(tally.accepted, kCases / 20);
    EXPECT_GT(tally.rejected, kCases / 2);
  }
}

// ---------------------------------------------------------------------------------------------
// check(): sizes and finiteness

// makeState/makeCommand carry negative seqs to test the wire layout's signs; a valid message does not.
arm::joint_state_t validState() {
  arm::joint_state_t m = makeState(3);
  m.command_seq = -1;
  return m;
}
arm::joint_command_t validCommand() {
  arm::joint_command_t m = makeCommand(3);
  m.state_seq = 41;
  return m;
}

TEST(Check, AcceptsWellFormedMessages) {
  EXPECT_EQ(check(validState()), std::nullopt);
  EXPECT_EQ(check(validCommand()), std::nullopt);
  EXPECT_EQ(check(makeJointTarget(3)), std::nullopt);
  EXPECT_EQ(check(makePoseTarget()), std::nullopt);
  arm::pose_target_t far = makePoseTarget();
  far.x = 1e300;  // finite: reachability is the controller's business
  EXPECT_EQ(check(far), std::nullopt);
}

TEST(Check, SeqAndUtimeOutOfRangeAreRefused) {
  arm::joint_state_t state = validState();
  state.seq = -1;
  EXPECT_EQ(check(state), DropReason::OutOfRange);
  state = validState();
  state.command_seq = -2;  // -1 means "none"; below that is nothing
  EXPECT_EQ(check(state), DropReason::OutOfRange);
  state = validState();
  state.utime = -5;
  EXPECT_EQ(check(state), DropReason::OutOfRange);

  arm::joint_command_t command = validCommand();
  command.seq = -1;
  EXPECT_EQ(check(command), DropReason::OutOfRange);
  command = validCommand();
  command.state_seq = -1;  // answers no state
  EXPECT_EQ(check(command), DropReason::OutOfRange);

  arm::joint_target_t joint = makeJointTarget(3);
  joint.utime = 0;  // 0 is "no target" in the controller's status
  EXPECT_EQ(check(joint), DropReason::OutOfRange);
  arm::pose_target_t pose = makePoseTarget();
  pose.utime = 0;
  EXPECT_EQ(check(pose), DropReason::OutOfRange);
  for (const int8_t elbow : std::initializer_list<int8_t>{-1, 4, 127}) {
    pose = makePoseTarget();
    pose.elbow = elbow;
    EXPECT_EQ(check(pose), DropReason::OutOfRange) << int{elbow};
  }
}

TEST(StreamOrder, NewRepeatAndOutOfOrder) {
  StreamOrder order;
  EXPECT_EQ(order.next(5, 100), StreamOrder::Verdict::New);
  EXPECT_EQ(order.next(5, 100), StreamOrder::Verdict::Repeat) << "a state published again";
  EXPECT_EQ(order.next(7, 120), StreamOrder::Verdict::New) << "a gap is new (and lost samples), not out of order";
  EXPECT_EQ(order.next(6, 130), StreamOrder::Verdict::OutOfOrder) << "seq back";
  EXPECT_EQ(order.next(7, 125), StreamOrder::Verdict::OutOfOrder) << "same seq, other utime";
  EXPECT_EQ(order.next(8, 110), StreamOrder::Verdict::OutOfOrder) << "utime back";
  EXPECT_EQ(order.lastSeq(), 7);
  order.reset();
  EXPECT_EQ(order.next(0, 1), StreamOrder::Verdict::New) << "after a reset a restarted source counts from 0";
}

TEST(Check, WrongNumberOfJointsIsWrongSize) {
  for (int n : {0, 1, 2, 4, 5, 64}) {
    SCOPED_TRACE(n);
    EXPECT_EQ(check(makeState(n)), DropReason::WrongSize);
    EXPECT_EQ(check(makeCommand(n)), DropReason::WrongSize);
    EXPECT_EQ(check(makeJointTarget(n)), DropReason::WrongSize);
  }
}

TEST(Check, ZeroJointsDecodedIntoAWarmMessageIsWrongSize) {
  // lcm-gen's decoder leaves the arrays alone for num_joints 0, so the stale values stay behind.
  arm::joint_state_t warm;
  const Bytes three = encode(makeState(3));
  const Bytes zero = encode(makeState(0));
  ASSERT_TRUE(decodeChecked(warm, three.data(), three.size()));
  ASSERT_TRUE(decodeChecked(warm, zero.data(), zero.size()));
  EXPECT_EQ(warm.num_joints, 0);
  EXPECT_EQ(check(warm), DropReason::WrongSize);
}

TEST(Check, NonFiniteInAnyArrayElementIsNonFinite) {
  for (const double bad : {kNaN, kInf, -kInf}) {
    for (size_t i = 0; i < 3; ++i) {
      SCOPED_TRACE("value " + std::to_string(bad) + " at index " + std::to_string(i));
      arm::joint_state_t s1 = makeState(3);
      s1.position[i] = bad;
      EXPECT_EQ(check(s1), DropReason::NonFinite);
      arm::joint_state_t s2 = makeState(3);
      s2.velocity[i] = bad;
      EXPECT_EQ(check(s2), DropReason::NonFinite);
      arm::joint_state_t s3 = makeState(3);
      s3.torque[i] = bad;
      EXPECT_EQ(check(s3), DropReason::NonFinite);
      arm::joint_command_t c = makeCommand(3);
      c.torque[i] = bad;
      EXPECT_EQ(check(c), DropReason::NonFinite);
      arm::joint_target_t t = makeJointTarget(3);
      t.position[i] = bad;
      EXPECT_EQ(check(t), DropReason::NonFinite);
    }
  }
}

TEST(Check, NonFinitePoseIsNonFinite) {
  for (const double bad : {kNaN, kInf, -kInf}) {
    SCOPED_TRACE(bad);
    arm::pose_target_t px = makePoseTarget();
    px.x = bad;
    EXPECT_EQ(check(px), DropReason::NonFinite);
    arm::pose_target_t py = makePoseTarget();
    py.y = bad;
    EXPECT_EQ(check(py), DropReason::NonFinite);
    arm::pose_target_t pa = makePoseTarget();
    pa.alpha = bad;
    EXPECT_EQ(check(pa), DropReason::NonFinite);
  }
}

TEST(Check, NonFiniteSurvivesTheWireAndIsCaughtAfterDecoding) {
  arm::joint_state_t s = makeState(3);
  s.velocity[2] = kNaN;
  const Bytes bytes = encode(s);
  arm::joint_state_t decoded;
  ASSERT_TRUE(decodeChecked(decoded, bytes.data(), bytes.size()));
  EXPECT_EQ(check(decoded), DropReason::NonFinite);
}

TEST(Check, ToJointVectorCopiesTheFirstThree) {
  EXPECT_EQ(toJointVector({1.0, -2.0, 3.5}), JointVector(1.0, -2.0, 3.5));
}

// ---------------------------------------------------------------------------------------------
// DropCounters

TEST(DropCounters, CountPerReason) {
  DropCounters counters;
  EXPECT_EQ(counters.total(), 0);
  counters.count(DropReason::Undecodable);
  counters.count(DropReason::NonFinite);
  counters.count(DropReason::NonFinite);
  counters.count(DropReason::WrongSize);
  counters.count(DropReason::NonFinite);
  EXPECT_EQ(counters.undecodable, 1);
  EXPECT_EQ(counters.wrong_size, 1);
  EXPECT_EQ(counters.non_finite, 3);
  EXPECT_EQ(counters.total(), 5);
}

TEST(DropCounters, ReasonsHaveDistinctNames) {
  const std::string a = toString(DropReason::Undecodable);
  const std::string b = toString(DropReason::WrongSize);
  const std::string c = toString(DropReason::NonFinite);
  EXPECT_FALSE(a.empty());
  EXPECT_NE(a, b);
  EXPECT_NE(b, c);
  EXPECT_NE(a, c);
}

}  // namespace
}  // namespace arm
