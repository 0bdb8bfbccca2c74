#include "arm_can/mit_mode.hpp"
#include "config/sections.hpp"

namespace arm {
namespace {

// [can.mit]: each joint's model, resolved into its ranges; "custom" takes them from [can.mit.custom].
void readMit(TableReader mit, MitConfig& out) {
  std::string expected = "one of";
  for (const auto& preset : can::mit::presets()) expected += std::string(" \"") + preset.name + "\"";
  expected += " \"custom\"";
  mit.texts("models", out.models, [](const std::string& model) {
    return model == "custom" || can::mit::presetNamed(model).has_value();
  }, expected);
  MitConfig custom = out;  // the custom ranges default to the default model's
  TableReader ranges = mit.section("custom");
  ranges.joints("position_rad", custom.position_rad, kPositive);
  ranges.joints("velocity_rad_s", custom.velocity_rad_s, kPositive);
  ranges.joints("torque_Nm", custom.torque_Nm, kPositive);
  ranges.joints("kp_max", custom.kp_max, kPositive);
  ranges.joints("kd_max", custom.kd_max, kPositive);
  ranges.rejectUnknownKeys();
  for (int i = 0; i < kNumJoints; ++i) {
    const auto preset = can::mit::presetNamed(out.models[static_cast<size_t>(i)]);
    const can::mit::Ranges r = preset ? *preset
                                      : can::mit::Ranges{custom.position_rad[i], custom.velocity_rad_s[i],
                                                         custom.torque_Nm[i], custom.kp_max[i], custom.kd_max[i]};
    out.position_rad[i] = r.position_rad;
    out.velocity_rad_s[i] = r.velocity_rad_s;
    out.torque_Nm[i] = r.torque_Nm;
    out.kp_max[i] = r.kp_max;
    out.kd_max[i] = r.kd_max;
  }
  mit.choice<bool>("reply_id", out.reply_on_master, {{"master", true}, {"motor", false}});
  mit.integer("master_id", out.master_id, 0, 0x7FF);
  mit.rejectUnknownKeys();
}

}  // namespace

void readCan(TableReader can, CanConfig& out) {
  can.text("interface", out.interface);
  can.number("bitrate_bps", out.bitrate_bps, kPositive);
  can.choice<std::string>("protocol", out.protocol, {{"odrive", "odrive"}, {"mit", "mit"}});
  // ODrive node ids have 6 bits; an MIT motor id is the whole 11-bit frame id, but ids above 0x7F are unusual.
  can.integers("node_ids", out.node_ids, [](int64_t v) { return v >= 0 && v <= 0x3F; }, "a node id in [0, 63]");
  can.joints("gear_ratios", out.gear_ratios, kPositive);
  can.integers("directions", out.directions, [](int64_t v) { return v == 1 || v == -1; }, "1 or -1");
  can.joints("zero_offsets_turns", out.zero_offsets_turns, kFinite);
  can.joints(can.renamed("torque_limit_Nm", "torque_limits_Nm"), out.torque_limits_Nm, kPositive);
  readMit(can.section("mit"), out.mit);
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
  // MIT replies carry the motor id in byte 0; one equal to the master id would be read as its own reply id.
  if (out.protocol == "mit" && out.mit.reply_on_master) {
    for (size_t i = 0; i < out.node_ids.size(); ++i) {
      if (out.node_ids[i] == out.mit.master_id) {
        throw ConfigError("config key '" + can.name("node_ids") + "': joint " + std::to_string(i + 1) +
                          " has id " + std::to_string(out.node_ids[i]) + ", which is can.mit.master_id, the id " +
                          "MIT drives reply on; give the motor another id");
      }
    }
  }
  can.rejectUnknownKeys();
}

}  // namespace arm
