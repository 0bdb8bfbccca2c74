#include "arm_can/mit_mode.hpp"

#include <algorithm>
#include <cmath>

namespace arm::can::mit {
namespace {

constexpr int kPositionBits = 16;
constexpr int kFieldBits = 12;

double clamped(double x, double lo, double hi) { return std::isnan(x) ? std::clamp(0.0, lo, hi) : std::clamp(x, lo, hi); }

CanFrame special(uint8_t motor_id, uint8_t last) {
  CanFrame f;
  f.id = motor_id;
  f.len = 8;
  f.data = {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, last};
  return f;
}

}  // namespace

const std::vector<Preset>& presets() {
  static const std::vector<Preset> kPresets = {
      {"AK80-9", {12.5, 50.0, 18.0, 500.0, 5.0}},      {"AK60-6", {12.5, 45.0, 15.0, 500.0, 5.0}},
      {"AK10-9", {12.5, 50.0, 65.0, 500.0, 5.0}},      {"AK70-10", {12.5, 50.0, 25.0, 500.0, 5.0}},
      {"mini-cheetah", {12.5, 45.0, 18.0, 500.0, 5.0}},
  };
  return kPresets;
}

std::optional<Ranges> presetNamed(const std::string& name) {
  for (const Preset& p : presets()) {
    if (name == p.name) return p.ranges;
  }
  return std::nullopt;
}

uint32_t toUnsigned(double x, double lo, double hi, int bits) {
  const double top = static_cast<double>((1u << bits) - 1u);
  return static_cast<uint32_t>((x - lo) * top / (hi - lo));
}

double fromUnsigned(uint32_t u, double lo, double hi, int bits) {
  const double top = static_cast<double>((1u << bits) - 1u);
  return static_cast<double>(u) * (hi - lo) / top + lo;
}

CanFrame encodeCommand(uint8_t motor_id, const Command& c, const Ranges& r) {
  const uint32_t p = toUnsigned(clamped(c.position_rad, -r.position_rad, r.position_rad), -r.position_rad,
                                r.position_rad, kPositionBits);
  const uint32_t v = toUnsigned(clamped(c.velocity_rad_s, -r.velocity_rad_s, r.velocity_rad_s), -r.velocity_rad_s,
                                r.velocity_rad_s, kFieldBits);
  const uint32_t kp = toUnsigned(clamped(c.kp, 0.0, r.kp_max), 0.0, r.kp_max, kFieldBits);
  const uint32_t kd = toUnsigned(clamped(c.kd, 0.0, r.kd_max), 0.0, r.kd_max, kFieldBits);
  uint32_t t = toUnsigned(clamped(c.torque_Nm, -r.torque_Nm, r.torque_Nm), -r.torque_Nm, r.torque_Nm, kFieldBits);
  CanFrame f;
  f.id = motor_id;
  f.len = 8;
  auto pack = [&] {
    f.data = {static_cast<uint8_t>(p >> 8),
              static_cast<uint8_t>(p & 0xFF),
              static_cast<uint8_t>(v >> 4),
              static_cast<uint8_t>(((v & 0xF) << 4) | (kp >> 8)),
              static_cast<uint8_t>(kp & 0xFF),
              static_cast<uint8_t>(kd >> 4),
              static_cast<uint8_t>(((kd & 0xF) << 4) | (t >> 8)),
              static_cast<uint8_t>(t & 0xFF)};
  };
  pack();
  if (isSpecialFrame(f)) {
    t = 0xFFB;  // the torque one step below the three codes that would read as enter, exit or set zero
    pack();
  }
  return f;
}

CanFrame encodeReply(uint32_t can_id, const Reply& reply, const Ranges& r, uint8_t dlc) {
  // The firmware's (int) cast, then only the low bits go on the wire.
  auto wrapped = [](double x, double lo, double hi, int bits) {
    const double top = static_cast<double>((1u << bits) - 1u);
    const auto v = static_cast<int64_t>((x - lo) * top / (hi - lo));
    return static_cast<uint32_t>(v) & ((1u << bits) - 1u);
  };
  const uint32_t p = wrapped(reply.position_rad, -r.position_rad, r.position_rad, kPositionBits);
  const uint32_t v = wrapped(reply.velocity_rad_s, -r.velocity_rad_s, r.velocity_rad_s, kFieldBits);
  const uint32_t t = wrapped(reply.torque_Nm, -r.torque_Nm, r.torque_Nm, kFieldBits);
  CanFrame f;
  f.id = can_id;
  f.len = dlc == 8 ? 8 : 6;
  f.data = {reply.driver_id,
            static_cast<uint8_t>(p >> 8),
            static_cast<uint8_t>(p & 0xFF),
            static_cast<uint8_t>(v >> 4),
            static_cast<uint8_t>(((v & 0xF) << 4) | (t >> 8)),
            static_cast<uint8_t>(t & 0xFF),
            reply.temperature_raw.value_or(0),
            reply.error_code.value_or(0)};
  if (f.len == 6) f.data[6] = f.data[7] = 0;
  return f;
}

std::optional<Command> decodeCommand(const CanFrame& f, const Ranges& r) {
  if (f.rtr || f.error || f.len != 8 || isSpecialFrame(f)) return std::nullopt;
  const auto& d = f.data;
  Command c;
  c.position_rad = fromUnsigned((uint32_t{d[0]} << 8) | d[1], -r.position_rad, r.position_rad, kPositionBits);
  c.velocity_rad_s = fromUnsigned((uint32_t{d[2]} << 4) | (d[3] >> 4), -r.velocity_rad_s, r.velocity_rad_s, kFieldBits);
  c.kp = fromUnsigned(((uint32_t{d[3]} & 0xF) << 8) | d[4], 0.0, r.kp_max, kFieldBits);
  c.kd = fromUnsigned((uint32_t{d[5]} << 4) | (d[6] >> 4), 0.0, r.kd_max, kFieldBits);
  c.torque_Nm = fromUnsigned(((uint32_t{d[6]} & 0xF) << 8) | d[7], -r.torque_Nm, r.torque_Nm, kFieldBits);
  return c;
}

CanFrame zeroCommand(uint8_t motor_id, const Ranges& ranges) { return encodeCommand(motor_id, Command{}, ranges); }
CanFrame enterMotorMode(uint8_t motor_id) { return special(motor_id, 0xFC); }
CanFrame exitMotorMode(uint8_t motor_id) { return special(motor_id, 0xFD); }
CanFrame setZero(uint8_t motor_id) { return special(motor_id, 0xFE); }

bool isSpecialFrame(const CanFrame& f) {
  if (f.len != 8) return false;
  for (int i = 0; i < 7; ++i) {
    if (f.data[static_cast<size_t>(i)] != 0xFF) return false;
  }
  return f.data[7] >= 0xFC && f.data[7] <= 0xFE;
}

std::optional<Reply> decodeReply(const CanFrame& f, const Ranges& r) {
  if (f.rtr || f.error || (f.len != 6 && f.len != 8)) return std::nullopt;
  const auto& d = f.data;
  const uint32_t p = (uint32_t{d[1]} << 8) | d[2];
  const uint32_t v = (uint32_t{d[3]} << 4) | (d[4] >> 4);
  const uint32_t t = ((uint32_t{d[4]} & 0xF) << 8) | d[5];
  Reply reply;
  reply.driver_id = d[0];
  reply.position_rad = fromUnsigned(p, -r.position_rad, r.position_rad, kPositionBits);
  reply.velocity_rad_s = fromUnsigned(v, -r.velocity_rad_s, r.velocity_rad_s, kFieldBits);
  reply.torque_Nm = fromUnsigned(t, -r.torque_Nm, r.torque_Nm, kFieldBits);
  if (f.len == 8) {
    reply.temperature_raw = d[6];
    reply.error_code = d[7];
  }
  return reply;
}

}  // namespace arm::can::mit
