#include "scenario.hpp"

#include <arm/pose_target_t.hpp>
#include <fmt/format.h>

#include <cmath>
#include <set>
#include <toml++/toml.h>

#include "arm_config/config.hpp"

namespace arm::sim {
namespace {

constexpr double kDegree = M_PI / 180.0;

class MoveReader {
 public:
  MoveReader(const std::string& path, size_t index, const toml::table& table)
      : where_(fmt::format("{}: move {}", path, index + 1)), table_(table) {}

  [[noreturn]] void fail(const std::string& why) const { throw ConfigError(where_ + ": " + why); }

  bool has(const char* key) const { return table_.contains(key); }

  // Exactly `n` finite numbers.
  std::vector<double> numbers(const char* key, size_t n) const {
    const toml::array* array = table_[key].as_array();
    if (array == nullptr || array->size() != n) fail(fmt::format("{} must be an array of {} numbers", key, n));
    std::vector<double> out;
    for (const toml::node& item : *array) {
      const std::optional<double> v = item.value<double>();
      if (!v || !std::isfinite(*v)) fail(fmt::format("{} must be an array of {} finite numbers", key, n));
      out.push_back(*v);
    }
    return out;
  }

  // Seconds of simulated time, up to a day: a scenario is a test, not a life.
  double seconds(const char* key, double fallback, bool zero_allowed) const {
    constexpr double kMaxSeconds = 86400.0;
    if (!has(key)) return fallback;
    const std::optional<double> v = table_[key].value<double>();
    if (!v || !std::isfinite(*v) || *v < 0 || (*v == 0 && !zero_allowed) || *v > kMaxSeconds) {
      fail(fmt::format("{} must be a {} number of seconds, at most {:.0f}", key, zero_allowed ? "non-negative" : "positive",
                       kMaxSeconds));
    }
    return *v;
  }

  int8_t elbow() const {
    if (!has("elbow")) return arm::pose_target_t::ELBOW_DEFAULT;
    const std::optional<std::string> v = table_["elbow"].value<std::string>();
    if (v == "default") return arm::pose_target_t::ELBOW_DEFAULT;
    if (v == "up") return arm::pose_target_t::ELBOW_UP;
    if (v == "down") return arm::pose_target_t::ELBOW_DOWN;
    if (v == "nearest") return arm::pose_target_t::ELBOW_NEAREST;
    fail("elbow must be one of \"default\", \"up\", \"down\", \"nearest\"");
  }

  bool expectRejection() const {
    if (!has("expect")) return false;
    const std::optional<std::string> v = table_["expect"].value<std::string>();
    if (v == "reached") return false;
    if (v == "rejected") return true;
    fail("expect must be \"reached\" or \"rejected\"");
  }

  void rejectUnknownKeys() const {
    static const std::set<std::string> known{"pose", "joints", "elbow", "timeout_s", "dwell_s", "expect"};
    for (const auto& [key, value] : table_) {
      if (known.count(std::string(key.str())) == 0) fail(fmt::format("unknown key '{}'", key.str()));
    }
  }

 private:
  std::string where_;
  const toml::table& table_;
};

ScenarioMove readMove(const std::string& path, size_t index, const toml::table& table) {
  const MoveReader r(path, index, table);
  r.rejectUnknownKeys();
  if (r.has("pose") == r.has("joints")) r.fail("give either pose = [x, y, alpha_deg] or joints = [q1, q2, q3] (degrees)");
  ScenarioMove move;
  if (r.has("pose")) {
    const std::vector<double> p = r.numbers("pose", 3);
    move.kind = ScenarioMove::Kind::Pose;
    move.x_m = p[0];
    move.y_m = p[1];
    move.alpha_rad = p[2] * kDegree;
    move.elbow = r.elbow();
  } else {
    if (r.has("elbow")) r.fail("elbow belongs to a pose move");
    const std::vector<double> q = r.numbers("joints", kNumJoints);
    move.kind = ScenarioMove::Kind::Joints;
    for (int i = 0; i < kNumJoints; ++i) move.q_rad[i] = q[static_cast<size_t>(i)] * kDegree;
  }
  move.timeout_s = r.seconds("timeout_s", move.timeout_s, false);
  move.dwell_s = r.seconds("dwell_s", move.dwell_s, true);
  move.expect_rejection = r.expectRejection();
  return move;
}

}  // namespace

std::string ScenarioMove::describe() const {
  if (kind == Kind::Pose) return fmt::format("pose ({:.3f} m, {:.3f} m, {:.1f} deg)", x_m, y_m, alpha_rad / kDegree);
  return fmt::format("joints ({:.1f}, {:.1f}, {:.1f}) deg", q_rad[0] / kDegree, q_rad[1] / kDegree, q_rad[2] / kDegree);
}

std::vector<ScenarioMove> loadScenario(const std::string& path) {
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw ConfigError(fmt::format("{}:{}:{}: not a readable TOML scenario: {}", path, e.source().begin.line,
                                  e.source().begin.column, e.description()));
  }
  for (const auto& [key, value] : root) {
    if (key.str() != "move") throw ConfigError(fmt::format("{}: unknown key '{}' (a scenario is a list of [[move]])", path, key.str()));
  }
  const toml::array* moves = root["move"].as_array();
  if (moves == nullptr || moves->empty()) throw ConfigError(path + ": no [[move]] in the scenario");
  std::vector<ScenarioMove> out;
  for (size_t i = 0; i < moves->size(); ++i) {
    const toml::table* table = (*moves)[i].as_table();
    if (table == nullptr) throw ConfigError(fmt::format("{}: move {} is not a table", path, i + 1));
    out.push_back(readMove(path, i, *table));
  }
  return out;
}

}  // namespace arm::sim
