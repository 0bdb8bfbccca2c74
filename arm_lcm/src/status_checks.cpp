#include "arm_lcm/status_checks.hpp"

#include <cstring>

#include "arm_lcm/message_checks.hpp"
#include "arm_math/types.hpp"

namespace arm {
namespace {

// Walks LCM's wire format (big-endian; a string is an int32 length counting its NUL, then the bytes and the
// NUL) and fails at the first field that does not fit.
class WireWalk {
 public:
  WireWalk(const uint8_t* data, size_t size) : data_(data), size_(size) { skip(8); }  // the fingerprint

  WireWalk& skip(size_t bytes) {
    if (ok_ && bytes <= size_ - pos_) {
      pos_ += bytes;
    } else {
      ok_ = false;
    }
    return *this;
  }
  WireWalk& string() {
    int32_t length = 0;
    if (!readInt32(length) || length < 1 || static_cast<size_t>(length) > kMaxStatusString + 1 ||
        static_cast<size_t>(length) > size_ - pos_) {
      ok_ = false;
      return *this;
    }
    // exactly one NUL, the last byte: an embedded NUL would not survive a re-encode
    if (std::memchr(data_ + pos_, 0, static_cast<size_t>(length)) != data_ + pos_ + length - 1) ok_ = false;
    return skip(static_cast<size_t>(length));
  }
  WireWalk& strings(int count) {
    for (int i = 0; i < count; ++i) string();
    return *this;
  }
  // An array length that must equal expected.
  WireWalk& count(int32_t expected) {
    int32_t value = 0;
    if (!readInt32(value) || value != expected) ok_ = false;
    return *this;
  }
  // An array length from 0 to max.
  WireWalk& countUpTo(int32_t max, int32_t& value) {
    if (!readInt32(value) || value < 0 || value > max) ok_ = false;
    return *this;
  }
  bool complete() const { return ok_ && pos_ == size_; }

 private:
  bool readInt32(int32_t& value) {
    if (!ok_ || size_ - pos_ < 4) return false;
    const uint8_t* p = data_ + pos_;
    value = static_cast<int32_t>(uint32_t{p[0]} << 24 | uint32_t{p[1]} << 16 | uint32_t{p[2]} << 8 | p[3]);
    pos_ += 4;
    return true;
  }

  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
  bool ok_ = size_ >= 8;
};

constexpr size_t kI8 = 1, kI32 = 4, kI64 = 8, kF64 = 8;
constexpr int kN = kNumJoints;
constexpr size_t kRealTimeFigures = 3 * kF64 + 4 * kI64 + 3 * kF64;  // plant and bridge status: round trip, ticks, jitter

// Every status's authentication fields: auth, auth_key_id, auth_accept_key_id, the 5 counters, auth_key_error.
void walkAuthFigures(WireWalk& walk) { walk.string().string().string().skip(5 * kI64).string(); }

template <class Message>
bool decodeWalked(Message& message, const WireWalk& walk, const uint8_t* data, size_t size) {
  return size <= kMaxStatusBytes && walk.complete() &&
         message.decode(data, 0, static_cast<int>(size)) == static_cast<int>(size);
}

}  // namespace

bool decodeChecked(arm::controller_status_t& message, const uint8_t* data, size_t size) {
  WireWalk walk(data, size);
  walk.skip(kI64).string().string();                                         // utime, mode, message
  walk.skip(kI8 + kI64 + 3 * kF64 + kI8 + kI64).string();                    // target ..., last_rejection
  walk.count(kN).skip(5 * kN * kF64);                                        // target_q, q_ref, q, q_error, torque
  walk.skip(3 * kF64 + 3 * kF64 + 2 * kF64);                                 // tool_pose ... trajectory_progress
  walk.skip(kI8 + 6 * kF64 + kI8 + 3 * kF64);                                // path_space ... path_curved, path_mid
  walk.string().skip(2 * kF64 + kI64 + 2 * kI8).string();                    // motion_state ... motion_reply
  walk.string().skip(2 * kI32);                                              // program_name, _move, _moves
  walk.skip(7 * kI64);                                                       // states_received ... dropped_non_finite
  walk.skip(4 * kI64);                                                       // states_lost ... dropped_not_increasing
  walk.skip(3 * kF64 + kI64);                                                // handler_latency_*, handler_count
  walkAuthFigures(walk);
  walk.string().skip(kI32 + 2 * kF64 + kI64).string().string();              // reflex ... reflex_unit
  walk.skip(kI8 + kN * kF64);                                                // contact, external_torque
  return decodeWalked(message, walk, data, size);
}

bool decodeChecked(arm::plant_status_t& message, const uint8_t* data, size_t size) {
  WireWalk walk(data, size);
  walk.skip(kI64).string().skip(kI8).string().string();  // utime, model, lockstep, command_link, message
  walk.skip(2 * kI64 + kF64 + 8 * kI64);                 // ticks, overruns, sim_time_s ... dropped_non_finite
  walk.skip(6 * kI64);                                   // commands_lost ... dropped_not_increasing
  walk.skip(kRealTimeFigures);                           // round_trip_* ... wakeup_jitter_*
  walkAuthFigures(walk);
  walk.string().skip(2 * kF64 + kI64);                   // reflex ... loop_delay_trips
  return decodeWalked(message, walk, data, size);
}

bool decodeChecked(arm::bridge_status_t& message, const uint8_t* data, size_t size) {
  WireWalk walk(data, size);
  walk.skip(kI64).string().string().skip(kI64).string().string();  // utime, state, message, ..., can_interface
  walk.count(kN).skip(kN * kI32).strings(kN).skip(kN * kI64).strings(kN).skip(kN * kI64);  // the axes
  walk.skip(4 * kI64).string();                                    // frames_sent ... error_frames, last_error_frame
  walk.skip(kI64 + 2 * kF64 + 9 * kI64);                           // malformed_frames ... dropped_non_finite
  walk.string().skip(6 * kI64);                                    // command_session ... dropped_not_increasing
  walk.skip(kRealTimeFigures);                                     // round_trip_* ... wakeup_jitter_*
  walkAuthFigures(walk);
  walk.string().skip(2 * kF64 + 2 * kI64);                         // reflex ... loop_delay_trips, commands_fitted
  return decodeWalked(message, walk, data, size);
}

bool decodeChecked(arm::bridge_command_t& message, const uint8_t* data, size_t size) {
  WireWalk walk(data, size);
  walk.skip(kI64).string().skip(kI32).skip(kAuthWireBytes);  // utime, action, joint, auth
  return decodeWalked(message, walk, data, size);
}

bool decodeChecked(arm::program_t& message, const uint8_t* data, size_t size) {
  constexpr size_t kMoveBytes = kI8 + 3 * kF64 + 2 * kF64 + kI8 + 3 * kF64;  // program_move_t, nested: no fingerprint
  WireWalk walk(data, size);
  int32_t moves = 0;
  walk.skip(kI64).string().countUpTo(arm::program_t::MAX_MOVES, moves);  // utime, name, num_moves
  walk.skip(static_cast<size_t>(moves) * kMoveBytes).skip(kAuthWireBytes);  // the moves, auth
  return decodeWalked(message, walk, data, size);
}

bool decodeChecked(arm::excitation_t& message, const uint8_t* data, size_t size) {
  constexpr size_t kCoefficients = 2 * 3 * arm::excitation_t::MAX_HARMONICS * kF64;  // a, b
  WireWalk walk(data, size);
  walk.skip(kI64).string().skip(kF64 + 2 * kI32 + 3 * kF64 + kCoefficients);  // utime, name ... q_start, a, b
  walk.skip(kAuthWireBytes);
  return decodeWalked(message, walk, data, size);
}

}  // namespace arm
