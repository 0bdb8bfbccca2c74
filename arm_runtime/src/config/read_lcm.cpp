#include "config/sections.hpp"

namespace arm {

void readLcm(TableReader lcm, LcmConfig& out) {
  lcm.text("url", out.url);
  lcm.text("channel_prefix", out.channel_prefix);
  lcm.rejectUnknownKeys();
}

}  // namespace arm
