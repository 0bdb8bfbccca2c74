#pragma once
// Checked decoding of the status and operator messages (controller, plant and bridge status, bridge commands).
// LCM 1.3.1's generated decoders resize every array to the length written in the message before they check that
// the bytes are there, and throw from std::string on a zero or negative string length: a hostile status of a few
// bytes would make armctl allocate gigabytes. So the wire layout is walked first, without allocating; only bytes
// that are exactly one well-formed message reach LCM's decoder.
#include <arm/bridge_command_t.hpp>
#include <arm/bridge_status_t.hpp>
#include <arm/controller_status_t.hpp>
#include <arm/excitation_t.hpp>
#include <arm/plant_status_t.hpp>
#include <arm/program_t.hpp>

#include <cstddef>
#include <cstdint>

namespace arm {

// Longest string accepted in a status field (messages in words, state names), in bytes.
constexpr size_t kMaxStatusString = 4096;
// Longest encoded status message accepted.
constexpr size_t kMaxStatusBytes = 64 * 1024;

// Each returns true when the bytes are exactly one message of the type, with 3 joints (or axes), every string
// at most kMaxStatusString bytes and free of NUL, and decodes it into message. Never throws; a warm message
// does not allocate for strings that fit its capacity.
bool decodeChecked(arm::controller_status_t& message, const uint8_t* data, size_t size);
bool decodeChecked(arm::plant_status_t& message, const uint8_t* data, size_t size);
bool decodeChecked(arm::bridge_status_t& message, const uint8_t* data, size_t size);
bool decodeChecked(arm::bridge_command_t& message, const uint8_t* data, size_t size);
// A program: at most program_t::MAX_MOVES moves. Its values are checked by the controller (program_message.hpp).
bool decodeChecked(arm::program_t& message, const uint8_t* data, size_t size);
// An excitation: its name is walked; its values are checked by the controller (excitation_message.hpp).
bool decodeChecked(arm::excitation_t& message, const uint8_t* data, size_t size);

}  // namespace arm
