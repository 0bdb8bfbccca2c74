#pragma once
// Every incoming message is decoded and checked here before anything else sees it.
// LCM 1.3.1's generated decoders resize arrays to the length written in the message before checking
// that the bytes are there, so a hostile length would allocate gigabytes or throw: the wire layout of
// each type is checked first.
#include <arm/drive_torque_t.hpp>
#include <arm/joint_command_t.hpp>
#include <arm/joint_state_t.hpp>
#include <arm/joint_target_t.hpp>
#include <arm/motion_command_t.hpp>
#include <arm/pose_target_t.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <optional>


namespace arm {

enum class DropReason { Undecodable, WrongSize, NonFinite, OutOfRange, NotIncreasing };
const char* toString(DropReason reason);

struct DropCounters {
  int64_t undecodable = 0;
  int64_t wrong_size = 0;
  int64_t non_finite = 0;
  int64_t out_of_range = 0;
  int64_t not_increasing = 0;

  void count(DropReason reason) {
    switch (reason) {
      case DropReason::Undecodable: ++undecodable; break;
      case DropReason::WrongSize: ++wrong_size; break;
      case DropReason::NonFinite: ++non_finite; break;
      case DropReason::OutOfRange: ++out_of_range; break;
      case DropReason::NotIncreasing: ++not_increasing; break;
    }
  }
  int64_t total() const { return undecodable + wrong_size + non_finite + out_of_range + not_increasing; }
};

// Byte layout of the encoded types that carry a num_joints array: the 8-byte fingerprint, then the
// fixed fields, then num_joints, then the arrays, then kTrailingBytes of fixed fields before auth. Tests check these
// against lcm-gen's encoder.
template <class Message>
struct WireLayout;
template <>
struct WireLayout<arm::joint_state_t> {
  static constexpr size_t kCountOffset = 8 + 3 * 8;      // after utime, seq, command_seq
  static constexpr size_t kBytesPerJoint = 3 * 8;        // position, velocity, torque
  static constexpr size_t kTrailingBytes = 1;            // reflex_hold
};
template <>
struct WireLayout<arm::joint_command_t> {
  static constexpr size_t kCountOffset = 8 + 3 * 8;      // after utime, seq, state_seq
  static constexpr size_t kBytesPerJoint = 5 * 8;        // torque, position_ref, velocity_ref, stiffness, damping
  static constexpr size_t kTrailingBytes = 0;
};
template <>
struct WireLayout<arm::joint_target_t> {
  static constexpr size_t kCountOffset = 8 + 8;          // after utime
  static constexpr size_t kBytesPerJoint = 8;            // position
  static constexpr size_t kTrailingBytes = 0;
};

// auth_t (sender, counter, MAC), the last field of every message that moves the arm (message_auth.hpp).
inline constexpr size_t kAuthWireBytes = 8 + 8 + 32;

// Decodes into a message kept by the caller, so that a warm message does not allocate.
// Returns false for bytes that are not exactly one message of this type.
template <class Message>
bool decodeChecked(Message& message, const uint8_t* data, size_t size) {
  using Layout = WireLayout<Message>;
  const size_t fixed = Layout::kCountOffset + 4 + Layout::kTrailingBytes + kAuthWireBytes;
  if (size < fixed || size > fixed + 64 * Layout::kBytesPerJoint) return false;
  uint8_t be[4];
  std::memcpy(be, data + Layout::kCountOffset, 4);
  const int64_t count = static_cast<int32_t>(uint32_t{be[0]} << 24 | uint32_t{be[1]} << 16 | uint32_t{be[2]} << 8 | be[3]);
  if (count < 0 || size != fixed + static_cast<size_t>(count) * Layout::kBytesPerJoint) return false;
  return message.decode(data, 0, static_cast<int>(size)) == static_cast<int>(size);
}

// The types of a fixed size: exactly that many bytes.
template <class Message>
bool decodeFixedSize(Message& message, const uint8_t* data, size_t size) {
  return size == static_cast<size_t>(message.getEncodedSize()) &&
         message.decode(data, 0, static_cast<int>(size)) == static_cast<int>(size);
}
inline bool decodeChecked(arm::pose_target_t& message, const uint8_t* data, size_t size) {
  return decodeFixedSize(message, data, size);
}
inline bool decodeChecked(arm::motion_command_t& message, const uint8_t* data, size_t size) {
  return decodeFixedSize(message, data, size);
}
inline bool decodeChecked(arm::drive_torque_t& message, const uint8_t* data, size_t size) {
  return decodeFixedSize(message, data, size);
}

template <class Vector>
bool allFinite(const Vector& values) {
  for (const double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

// Checks a decoded message on its own: sizes, finite values, ranges (seq >= 0, utime > 0, known enums).
// Nothing is returned for a message that is fit for use. Order (seq and utime increasing) depends on
// the stream and is checked by the receiver (StreamOrder, CommandGate).
std::optional<DropReason> check(const arm::joint_state_t& state);
std::optional<DropReason> check(const arm::joint_command_t& command);
std::optional<DropReason> check(const arm::joint_target_t& target);
std::optional<DropReason> check(const arm::pose_target_t& target);
// A motion command's action in words: "stop", "pause", "resume", "speed", "recover", or "motion" for an unknown one.
inline const char* motionActionName(int8_t action) {
  switch (action) {
    case arm::motion_command_t::STOP: return "stop";
    case arm::motion_command_t::PAUSE: return "pause";
    case arm::motion_command_t::RESUME: return "resume";
    case arm::motion_command_t::SET_SPEED: return "speed";
    case arm::motion_command_t::RECOVER: return "recover";
    default: return "motion";
  }
}
// The action must be known and utime > 0; a SET_SPEED's speed finite (its range is the controller's to refuse).
std::optional<DropReason> check(const arm::motion_command_t& command);
// A drive's torque report: both torques finite, joint in 0..kNumJoints-1, state_seq >= -1, utime >= 0.
std::optional<DropReason> check(const arm::drive_torque_t& report);

// Decodes and checks in one step: nothing for a message fit for use.
template <class Message>
std::optional<DropReason> decodeAndCheck(Message& message, const uint8_t* data, size_t size) {
  if (!decodeChecked(message, data, size)) return DropReason::Undecodable;
  return check(message);
}

// Within one stream, a sample is new when seq rises and utime does not go back; the same seq and utime
// again is a repeat (a state published again in lockstep). Anything else is out of order.
class StreamOrder {
 public:
  enum class Verdict { New, Repeat, OutOfOrder };
  Verdict next(int64_t seq, int64_t utime) {
    if (seq_ >= 0 && seq == seq_ && utime == utime_) return Verdict::Repeat;
    if (seq_ >= 0 && (seq <= seq_ || utime < utime_)) return Verdict::OutOfOrder;
    seq_ = seq;
    utime_ = utime;
    return Verdict::New;
  }
  int64_t lastSeq() const { return seq_; }
  void reset() { seq_ = -1; }  // a new source: the plant restarted after the stream went stale

 private:
  int64_t seq_ = -1;
  int64_t utime_ = 0;
};

}  // namespace arm
