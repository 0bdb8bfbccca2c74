#include "deployment_arm.hpp"

#include <filesystem>
#include <toml++/toml.h>

namespace arm::armctl {
namespace {

std::string text(const toml::table& table, const char* key, const std::string& where) {
  const toml::node* node = table.get(key);
  if (node == nullptr) return "";
  if (!node->is_string()) throw ConfigError(where + "." + key + " must be a string");
  return node->value<std::string>().value_or("");
}

// A path in the deployment file is relative to the file's folder, as tools/launch.sh reads it.
std::string beside(const std::string& deployment_path, const std::string& path) {
  if (path.empty() || std::filesystem::path(path).is_absolute()) return path;
  return (std::filesystem::absolute(deployment_path).parent_path() / path).lexically_normal().string();
}

}  // namespace

void applyDeploymentArm(const std::string& deployment_path, const std::string& arm, CommonOptions& options) {
  toml::table doc;
  try {
    doc = toml::parse_file(deployment_path);
  } catch (const toml::parse_error& e) {
    throw ConfigError("--deployment '" + deployment_path + "': " + std::string(e.description()));
  }
  const toml::table* arms = doc["arms"].as_table();
  const toml::table* spec = arms != nullptr ? (*arms)[arm].as_table() : nullptr;
  if (spec == nullptr) {
    std::string names;
    if (arms != nullptr) {
      for (const auto& [name, node] : *arms) names += (names.empty() ? "" : ", ") + std::string(name.str());
    }
    throw ConfigError("--arm " + arm + ": " + deployment_path + " has no [arms." + arm + "] (" +
                      (names.empty() ? "it names no arms" : "its arms: " + names) + ")");
  }
  const std::string where = deployment_path + ": arms." + arm;
  const std::string prefix = text(*spec, "channel_prefix", where);
  if (prefix.empty()) throw ConfigError(where + " has no channel_prefix");
  checkChannelPrefix(prefix, where + ".channel_prefix");
  if (!options.channel_prefix) options.channel_prefix = prefix;
  if (!options.lcm_url) {
    const std::string url = text(doc, "lcm_url", deployment_path);
    if (!url.empty()) options.lcm_url = url;
  }
  if (options.config_path.empty()) {
    std::string config = text(*spec, "config", where);
    if (config.empty()) config = text(doc, "config", deployment_path);
    options.config_path = beside(deployment_path, config);
  }
  // Before the command line's own --set lines, so that one of those still wins.
  for (const char* key : {"accept_key_file", "key_file"}) {
    const std::string path = beside(deployment_path, text(*spec, key, where));
    if (!path.empty()) options.overrides.insert(options.overrides.begin(), "security." + std::string(key) + " = '" + path + "'");
  }
}

}  // namespace arm::armctl
