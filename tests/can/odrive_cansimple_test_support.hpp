#pragma once
// What the ODrive CAN Simple codec tests share: a data frame written as candump prints it, and the check that a
// frame is exactly the one expected (unused bytes zero).
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <initializer_list>

#include "arm_can/can_frame.hpp"

namespace arm::can::testing {

// A data frame as candump would print it: id, then the bytes (len = their count).
inline CanFrame dataFrame(uint32_t id, std::initializer_list<uint8_t> bytes) {
  CanFrame frame;
  frame.id = id;
  frame.len = static_cast<uint8_t>(bytes.size());
  std::size_t i = 0;
  for (uint8_t b : bytes) frame.data.at(i++) = b;
  return frame;
}

inline void expectFrame(const CanFrame& actual, uint32_t id, std::initializer_list<uint8_t> bytes, bool rtr = false) {
  const CanFrame expected = [&] {
    CanFrame f = dataFrame(id, bytes);
    f.rtr = rtr;
    return f;
  }();
  EXPECT_EQ(actual.id, expected.id);
  EXPECT_EQ(actual.len, expected.len);
  EXPECT_EQ(actual.rtr, expected.rtr);
  EXPECT_FALSE(actual.error);
  EXPECT_EQ(actual.data, expected.data);  // also checks that unused bytes stay zero
}

}  // namespace arm::can::testing
