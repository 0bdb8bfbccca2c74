#pragma once
// The machinery every section reader uses: find a key, check its type and range, and name the dotted key
// and the value in every error. Only the section readers include it (arm::config_reader): arm_config's own
// (src/config/read_*.cpp) and each process's beside it (plant/plant_config.cpp, controller/controller_config.cpp,
// bridge/bridge_config.cpp). config.hpp does not, so toml++ stays out of the processes' code.
#include <array>
#include <cstdint>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "arm_config/config_error.hpp"
#include "arm_math/types.hpp"

namespace arm {

struct ConfigKeys;  // config/key_catalog.hpp: listConfigKeys() collects into it

// What a number must be, and how the error says so.
struct NumberRule {
  bool (*accepts)(double);
  const char* expected;
};
extern const NumberRule kFinite;       // any finite number
extern const NumberRule kPositive;     // > 0 and finite
extern const NumberRule kNonNegative;  // >= 0 and finite

// A value as TOML writes it, for error messages: "fast", [0.2, 0.2], 0.0.
std::string show(const toml::node& node);

// Reads one table, remembering which keys were asked for, so that any other key is reported.
// Reading a key that is not in the table leaves its default in place.
class TableReader {
 public:
  // `catalog`, when given, collects every key asked for (listConfigKeys).
  TableReader(const toml::table* table, std::string path, ConfigKeys* catalog = nullptr)
      : table_(table), path_(std::move(path)), catalog_(catalog) {}

  TableReader section(const std::string& key);

  void number(const std::string& key, double& out, const NumberRule& rule);
  void integer(const std::string& key, int& out, int min, int max);
  // An array of exactly `count` numbers, each as `rule` says, into out[0] .. out[count - 1].
  void numbers(const std::string& key, double* out, int count, const NumberRule& rule);
  void joints(const std::string& key, JointVector& out, const NumberRule& rule);
  void joints(const std::string& key, std::array<double, kNumJoints>& out, const NumberRule& rule);
  // Per joint a point in a plane: a number x (y stays as it is; callers default it to 0) or a pair [x, y].
  void jointPoints(const std::string& key, std::array<double, kNumJoints>& x, std::array<double, kNumJoints>& y,
                   const NumberRule& x_rule, const NumberRule& y_rule);
  void integers(const std::string& key, std::array<int, kNumJoints>& out, bool (*accepts)(int64_t),
                const std::string& expected);
  void texts(const std::string& key, std::array<std::string, kNumJoints>& out, bool (*accepts)(const std::string&),
             const std::string& expected);
  void flag(const std::string& key, bool& out);
  void text(const std::string& key, std::string& out);

  template <class Enum>
  void choice(const std::string& key, Enum& out, const std::vector<std::pair<std::string, Enum>>& options) {
    const toml::node* node = find(key);
    if (node == nullptr) return;
    std::string expected = "one of";
    for (const auto& [label, value] : options) {
      expected += " \"" + label + "\"";
      if (node->is_string() && node->as_string()->get() == label) {
        out = value;
        return;
      }
    }
    fail(name(key), *node, expected);
  }

  // A key renamed in this release. Returns the spelling the file uses, to read: the old one still works for
  // one release, with a warning; both at once is an error.
  std::string renamed(const std::string& key, const std::string& old_key);

  // A key that an older version read here: say where it went instead of only "not a known setting".
  void moved(const std::string& key, const std::string& new_key);

  // Every key of this table must have been read.
  void rejectUnknownKeys() const;

  std::string name(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  [[noreturn]] static void fail(const std::string& key, const toml::node& node, const std::string& expected);

 private:
  const toml::node* find(const std::string& key);    // a setting: counts as read, and goes into the catalog
  const toml::node* lookup(const std::string& key);  // a table or an old spelling: counts as read only
  static double toNumber(const std::string& key, const toml::node& node, const NumberRule& rule);

  const toml::table* table_;
  std::string path_;
  ConfigKeys* catalog_;
  std::set<std::string> used_;
};

}  // namespace arm
