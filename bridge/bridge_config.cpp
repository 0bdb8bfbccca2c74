#include "bridge_config.hpp"

#include "arm_config/table_reader.hpp"

namespace arm {

void readBridge(TableReader bridge, BridgeConfig& out) {
  bridge.number("command_timeout_ms", out.command_timeout_ms, kPositive);
  bridge.number("idle_timeout_ms", out.idle_timeout_ms, kPositive);
  bridge.number("encoder_timeout_ms", out.encoder_timeout_ms, kPositive);
  bridge.number("heartbeat_timeout_ms", out.heartbeat_timeout_ms, kPositive);
  bridge.number("startup_timeout_ms", out.startup_timeout_ms, kPositive);
  bridge.number("status_rate_hz", out.status_rate_hz, kPositive);
  bridge.number("answer_wait_ms", out.answer_wait_ms, kNonNegative);
  bridge.rejectUnknownKeys();
}

}  // namespace arm
