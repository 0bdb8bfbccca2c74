#include "config/sections.hpp"

namespace arm {

void readLoop(TableReader loop, LoopConfig& out) {
  loop.number("rate_hz", out.rate_hz, kPositive);
  loop.rejectUnknownKeys();
}

}  // namespace arm
