#include "config/sections.hpp"

namespace arm {

void readCan(TableReader can, CanConfig& out) {
  can.text("interface", out.interface);
  can.number("bitrate_bps", out.bitrate_bps, kPositive);
  can.choice<std::string>("protocol", out.protocol, {{"odrive", "odrive"}});
  can.integers("node_ids", out.node_ids, [](int64_t v) { return v >= 0 && v <= 0x3F; }, "a node id in [0, 63]");
  can.joints("gear_ratios", out.gear_ratios, kPositive);
  can.integers("directions", out.directions, [](int64_t v) { return v == 1 || v == -1; }, "1 or -1");
  can.joints("zero_offsets_turns", out.zero_offsets_turns, kFinite);
  can.joints(can.renamed("torque_limit_Nm", "torque_limits_Nm"), out.torque_limits_Nm, kPositive);
  // Two joints on one node would each drive the other's motor.
  for (size_t i = 0; i < out.node_ids.size(); ++i) {
    for (size_t j = i + 1; j < out.node_ids.size(); ++j) {
      if (out.node_ids[i] == out.node_ids[j]) {
        throw ConfigError("config key '" + can.name("node_ids") + "': joints " + std::to_string(i + 1) + " and " +
                          std::to_string(j + 1) + " share node id " + std::to_string(out.node_ids[i]) +
                          "; each needs its own");
      }
    }
  }
  can.rejectUnknownKeys();
}

}  // namespace arm
