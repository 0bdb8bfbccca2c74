#pragma once
// What the bus is given to sign and check its messages (arm_signing's MessageAuth is the one there is). The bus
// asks it per channel: what it covers is signed on the way out and checked on the way in, before any handler.
// Neither call may allocate, block or throw: they run on the tick.
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace arm {

class BusSigning {
 public:
  virtual ~BusSigning() = default;
  virtual bool covers(std::string_view channel) const = 0;
  // Signs an encoded message in place (its last bytes are its auth_t). False when it cannot.
  virtual bool seal(std::string_view channel, uint8_t* data, size_t size) noexcept = 0;
  // Whether a message taken in may reach the handlers; a rejected one is counted by the implementation.
  virtual bool accepts(std::string_view channel, const uint8_t* data, size_t size) noexcept = 0;
};

}  // namespace arm
