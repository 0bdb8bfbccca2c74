// MIT mode's codec against golden frames worked out by hand from the firmware's formulas (encode
// (x - lo) (2^bits - 1) / (hi - lo), truncated; decode u (hi - lo) / (2^bits - 1) + lo), on the AK80-9's ranges:
// p +-12.5 rad, v +-50 rad/s, t +-18 N m, kp 0..500, kd 0..5.
#include "arm_can/mit_mode.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace arm::can::mit {
namespace {

using Bytes = std::array<uint8_t, 8>;

const Ranges kAk80 = *presetNamed("AK80-9");

TEST(MitMode, TheZeroCommandIsMidScaleWithNoGains) {
  // p: 12.5 * 65535 / 25 = 32767.5 -> 0x7FFF; v: 50 * 4095 / 100 = 2047.5 -> 0x7FF; t likewise 0x7FF.
  const CanFrame f = zeroCommand(1, kAk80);
  EXPECT_EQ(f.id, 1u);
  EXPECT_EQ(f.len, 8);
  EXPECT_EQ(f.data, (Bytes{0x7F, 0xFF, 0x7F, 0xF0, 0x00, 0x00, 0x07, 0xFF}));
}

TEST(MitMode, EveryFieldLandsInItsBitsMostSignificantFirst) {
  // p 1.0: 13.5 * 2621.4 = 35388.9 -> 0x8A3C. v 2.0: 52 * 40.95 = 2129.4 -> 0x851. kp 50: 409.5 -> 0x199.
  // kd 1.0: 819 -> 0x333. t 3.0: 21 * 113.75 = 2388.75 -> 0x954.
  const CanFrame f = encodeCommand(3, {1.0, 2.0, 50.0, 1.0, 3.0}, kAk80);
  EXPECT_EQ(f.id, 3u);
  EXPECT_EQ(f.data, (Bytes{0x8A, 0x3C, 0x85, 0x11, 0x99, 0x33, 0x39, 0x54}));
}

TEST(MitMode, TheRangeEndsAreTheLowestAndHighestCodes) {
  // p +12.5 -> 0xFFFF, v -50 -> 0, kp 500 -> 0xFFF, kd 5 -> 0xFFF, t -18 -> 0.
  EXPECT_EQ(encodeCommand(1, {12.5, -50.0, 500.0, 5.0, -18.0}, kAk80).data,
            (Bytes{0xFF, 0xFF, 0x00, 0x0F, 0xFF, 0xFF, 0xF0, 0x00}));
  EXPECT_EQ(encodeCommand(1, {-12.5, 50.0, 0.0, 0.0, 18.0}, kAk80).data,
            (Bytes{0x00, 0x00, 0xFF, 0xF0, 0x00, 0x00, 0x0F, 0xFF}));
}

TEST(MitMode, ValuesBeyondTheRangesAreClampedAndNaNIsZero) {
  EXPECT_EQ(encodeCommand(1, {99.0, -1e9, 1e6, 42.0, -100.0}, kAk80).data,
            encodeCommand(1, {12.5, -50.0, 500.0, 5.0, -18.0}, kAk80).data);
  EXPECT_EQ(encodeCommand(1, {std::nan(""), std::nan(""), -3.0, -1.0, std::nan("")}, kAk80).data,
            zeroCommand(1, kAk80).data);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(encodeCommand(1, {inf, -inf, inf, inf, inf}, kAk80).data[0], 0xFF);
}

TEST(MitMode, NoCommandEverReadsAsASpecialFrame) {
  // Every field at its top with t at 0xFFC..0xFFE would be FF FF FF FF FF FF FF FC..FE: enter, exit, set zero.
  // t = 18 - 36 * k / 4095 for code 0xFFF - k.
  for (int k = 1; k <= 3; ++k) {
    const double t = fromUnsigned(0xFFFu - static_cast<uint32_t>(k), -18.0, 18.0, 12) + 1e-9;
    const CanFrame f = encodeCommand(1, {12.5, 50.0, 500.0, 5.0, t}, kAk80);
    EXPECT_FALSE(isSpecialFrame(f)) << "t code 0x" << std::hex << (0xFFF - k);
    EXPECT_EQ(f.data, (Bytes{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFB})) << "one torque step below";
  }
  EXPECT_EQ(encodeCommand(1, {12.5, 50.0, 500.0, 5.0, 18.0}, kAk80).data[7], 0xFF) << "the very top is no special frame";
}

TEST(MitMode, TheSpecialFramesAreAllOnesButTheirLastByte) {
  EXPECT_EQ(enterMotorMode(2).data, (Bytes{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFC}));
  EXPECT_EQ(exitMotorMode(2).data, (Bytes{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFD}));
  EXPECT_EQ(setZero(2).data, (Bytes{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFE}));
  EXPECT_EQ(setZero(2).id, 2u);
  for (const CanFrame& f : {enterMotorMode(2), exitMotorMode(2), setZero(2)}) EXPECT_TRUE(isSpecialFrame(f));
}

TEST(MitMode, AReplyDecodesToTheDriveUnitsAndKeepsItsId) {
  // 01 | 7F FF | 7F F | 7 FF: p 32767 * 25 / 65535 - 12.5, v 2047 * 100 / 4095 - 50, t 2047 * 36 / 4095 - 18.
  CanFrame f;
  f.id = 0;  // the master id, as Katz's firmware answers
  f.len = 6;
  f.data = {0x01, 0x7F, 0xFF, 0x7F, 0xF7, 0xFF, 0, 0};
  const auto r = decodeReply(f, kAk80);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->driver_id, 1);
  EXPECT_DOUBLE_EQ(r->position_rad, 32767.0 * 25.0 / 65535.0 - 12.5);
  EXPECT_DOUBLE_EQ(r->velocity_rad_s, 2047.0 * 100.0 / 4095.0 - 50.0);
  EXPECT_DOUBLE_EQ(r->torque_Nm, 2047.0 * 36.0 / 4095.0 - 18.0);
  EXPECT_FALSE(r->temperature_raw.has_value());
  // The newer CubeMars reply: the same, then temperature and error.
  f.len = 8;
  f.data[6] = 40;
  f.data[7] = 1;
  const auto r8 = decodeReply(f, kAk80);
  ASSERT_TRUE(r8.has_value());
  EXPECT_EQ(r8->temperature_raw, 40);
  EXPECT_EQ(r8->error_code, 1);
}

TEST(MitMode, AReplyAtTheRangeEndsStaysInRange) {
  CanFrame f;
  f.len = 6;
  f.data = {0x01, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0, 0};
  const auto top = decodeReply(f, kAk80);
  ASSERT_TRUE(top.has_value());
  EXPECT_DOUBLE_EQ(top->position_rad, 12.5);
  EXPECT_DOUBLE_EQ(top->velocity_rad_s, 50.0);
  EXPECT_DOUBLE_EQ(top->torque_Nm, 18.0);
  f.data = {0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0, 0};
  EXPECT_DOUBLE_EQ(decodeReply(f, kAk80)->position_rad, -12.5);
}

TEST(MitMode, AFrameThatIsNoReplyIsRefused) {
  CanFrame f;
  f.data = {0x01, 0x7F, 0xFF, 0x7F, 0xF7, 0xFF, 0, 0};
  for (const int len : {0, 5, 7}) {
    f.len = static_cast<uint8_t>(len);
    EXPECT_FALSE(decodeReply(f, kAk80).has_value()) << "DLC " << len;
  }
  f.len = 6;
  f.rtr = true;
  EXPECT_FALSE(decodeReply(f, kAk80).has_value());
  f.rtr = false;
  f.error = true;
  EXPECT_FALSE(decodeReply(f, kAk80).has_value());
}

TEST(MitMode, EncodeThenDecodeIsWithinOneStep) {
  for (const Preset& preset : presets()) {
    SCOPED_TRACE(preset.name);
    const Ranges& r = preset.ranges;
    for (double x = -r.position_rad; x <= r.position_rad; x += 0.37) {
      const uint32_t u = toUnsigned(x, -r.position_rad, r.position_rad, 16);
      EXPECT_NEAR(fromUnsigned(u, -r.position_rad, r.position_rad, 16), x, 2 * r.position_rad / 65535.0);
    }
  }
}

TEST(MitMode, ThePresetsHoldTheManualsRanges) {
  EXPECT_EQ(presets().size(), 5u);
  EXPECT_DOUBLE_EQ(presetNamed("AK10-9")->torque_Nm, 65.0);
  EXPECT_DOUBLE_EQ(presetNamed("AK60-6")->velocity_rad_s, 45.0);
  EXPECT_DOUBLE_EQ(presetNamed("AK70-10")->torque_Nm, 25.0);
  EXPECT_DOUBLE_EQ(presetNamed("mini-cheetah")->velocity_rad_s, 45.0);
  EXPECT_FALSE(presetNamed("AK99-1").has_value());
}

}  // namespace
}  // namespace arm::can::mit
