// Message checks: random and mutated bytes never crash decodeChecked, and it accepts exactly what an oracle
// written from the wire format alone accepts.
#include "arm_lcm/message_checks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <random>
#include <type_traits>

#include "message_checks_test_support.hpp"

namespace arm {
namespace {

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
  return count >= 0 && count <= 64 &&
         bytes.size() == fixed + static_cast<size_t>(count) * Layout::kBytesPerJoint + Layout::kTrailingBytes +
                             kAuthWireBytes;
}

template <>
bool oracleAccepts<arm::pose_target_t>(const Bytes& bytes) {
  if (bytes.size() != 8 + 8 + 3 * 8 + 1 + kAuthWireBytes) return false;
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

}  // namespace
}  // namespace arm
