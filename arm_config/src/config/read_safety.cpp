#include "config/sections.hpp"

namespace arm {

void readSafety(TableReader safety, SafetyConfig& out) {
  safety.choice<LimitPolicy>("on_limit", out.on_limit, {{"clamp", LimitPolicy::Clamp}, {"refuse", LimitPolicy::Refuse}});
  safety.number("conflict_window_ms", out.conflict_window_ms, kPositive);
  safety.rejectUnknownKeys();
}

}  // namespace arm
