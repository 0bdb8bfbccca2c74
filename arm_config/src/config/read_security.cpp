#include "config/sections.hpp"

namespace arm {

void readSecurity(TableReader security, SecurityConfig& out) {
  security.text("key_file", out.key_file);
  security.text("accept_key_file", out.accept_key_file);
  security.number("max_clock_offset_s", out.max_clock_offset_s, kPositive);
  security.rejectUnknownKeys();
}

}  // namespace arm
