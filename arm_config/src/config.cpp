// The config file: parse the TOML, lay the --set lines over it, then read each section (config/read_*.cpp)
// and check what spans sections (config/validate.cpp).
#include "arm_config/config.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "config/key_catalog.hpp"
#include "config/sections.hpp"

namespace arm {
namespace {

void mergeInto(toml::table& target, const toml::table& source) {
  for (const auto& [key, node] : source) {
    auto* existing = target.get(key);
    if (existing != nullptr && existing->is_table() && node.is_table()) {
      mergeInto(*existing->as_table(), *node.as_table());
    } else {
      target.insert_or_assign(key, node);
    }
  }
}

// The order matters where a section's defaults come from another: [dynamics] after [arm] and [loop].
void readConfig(const toml::table& root, SystemConfig& config, ConfigKeys* catalog = nullptr) {
  TableReader top(&root, "", catalog);
  readLcm(top.section("lcm"), config.lcm);
  readLoop(top.section("loop"), config.loop);
  readArm(top.section("arm"), config.geometry, config.limits);
  readDynamics(top.section("dynamics"), config.geometry, config.loop, config.dynamics);
  readPlant(top.section("plant"), config.plant);
  readController(top.section("controller"), config.controller);
  readCan(top.section("can"), config.can);
  readBridge(top.section("bridge"), config.bridge);
  readSafety(top.section("safety"), config.safety);
  readRealtime(top.section("realtime"), config.realtime);
  readSecurity(top.section("security"), config.security);
  top.rejectUnknownKeys();
  validate(config);
}

}  // namespace


SystemConfig parseConfig(const std::string& toml_text, const std::string& source_name,
                         const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    std::ostringstream out;
    out << source_name << ":" << e.source().begin.line << ":" << e.source().begin.column
        << ": not valid TOML: " << e.description();
    throw ConfigError(out.str());
  }
  for (const std::string& line : overrides) {
    try {
      mergeInto(root, toml::parse(line, std::string_view{"--set"}));
    } catch (const toml::parse_error& e) {
      throw ConfigError("--set '" + line + "': expected key = value in TOML, e.g. loop.rate_hz = 500 (" +
                        std::string(e.description()) + ")");
    }
  }
  SystemConfig config;
  readConfig(root, config);
  return config;
}

SystemConfig loadConfigFile(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream file(path);
  if (!file) throw ConfigError("--config '" + path + "': cannot open the file");
  std::ostringstream text;
  text << file.rdbuf();
  SystemConfig config = parseConfig(text.str(), path, overrides);
  // Key files named relative to the config file, so that a deployment's folder moves as a whole.
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  for (std::string* key : {&config.security.key_file, &config.security.accept_key_file}) {
    if (!key->empty() && std::filesystem::path(*key).is_relative()) *key = (folder / *key).lexically_normal().string();
  }
  return config;
}

ConfigKeys listConfigKeys() {
  ConfigKeys keys;
  SystemConfig config;
  readConfig(toml::table{}, config, &keys);
  return keys;
}

}  // namespace arm
