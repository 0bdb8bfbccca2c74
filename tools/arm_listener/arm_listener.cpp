#include "arm_listener/arm_listener.hpp"


#include <utility>

#include "arm_lcm/message_checks.hpp"
#include "arm_lcm/status_checks.hpp"

namespace arm {
namespace {
// Every message, so that garbage on a channel never hides the good message beside it.
constexpr LcmBus::Delivery kEach = LcmBus::Delivery::Each;
}  // namespace

ArmListener::ArmListener(LcmBus& bus, const Channels& channels) : bus_(bus) {
  bus_.subscribe(channels.controller_status, [this](const uint8_t* d, size_t n, int64_t) {
    if (decode(status_, d, n)) ++status_count_;
  }, kEach);
  bus_.subscribe(channels.plant_status, [this](const uint8_t* d, size_t n, int64_t) {
    if (decode(plant_status_, d, n)) ++plant_status_count_;
  }, kEach);
  bus_.subscribe(channels.bridge_status, [this](const uint8_t* d, size_t n, int64_t) {
    if (decode(bridge_status_, d, n)) ++bridge_status_count_;
  }, kEach);
  bus_.subscribe(channels.state, [this](const uint8_t* d, size_t n, int64_t) {
    if (decodeChecked(incoming_state_, d, n) && !check(incoming_state_)) {
      std::swap(state_, incoming_state_);  // a bad message never overwrites the last good state
      ++state_count_;
    } else {
      ++undecodable_;
    }
  }, kEach);
}

template <class Message>
bool ArmListener::decode(Message& message, const uint8_t* data, size_t size) {
  Message fresh;  // a message that fails half-way does not overwrite the last good one
  if (decodeChecked(fresh, data, size)) {  // the layout is walked first: no hostile length allocates
    message = std::move(fresh);
    return true;
  }
  ++undecodable_;
  return false;
}

bool ArmListener::spinOnce(int timeout_ms) { return bus_.handleWithin(timeout_ms) >= 0; }

}  // namespace arm
