#include <cstdio>
#include <string>

#include "config/sections.hpp"

namespace arm {

void readLcm(TableReader lcm, LcmConfig& out) {
  lcm.text("url", out.url);
  lcm.text("channel_prefix", out.channel_prefix);
  checkChannelPrefix(out.channel_prefix, "config key 'lcm.channel_prefix'");
  lcm.rejectUnknownKeys();
}

void checkChannelPrefix(const std::string& prefix, const std::string& source) {
  for (size_t i = 0; i < prefix.size(); ++i) {
    const auto byte = static_cast<unsigned char>(prefix[i]);
    if (byte >= 0x20 && byte != 0x7f) continue;
    char code[8];
    std::snprintf(code, sizeof code, "0x%02x", byte);
    throw ConfigError(source + ": the prefix holds a control character (" + code + " at byte " + std::to_string(i) +
                      "); channel names must be printable");
  }
}

}  // namespace arm
