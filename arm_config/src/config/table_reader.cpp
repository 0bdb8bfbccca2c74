#include "arm_config/table_reader.hpp"

#include <charconv>
#include <cmath>
#include <sstream>
#include <string_view>

#include <spdlog/spdlog.h>

#include "config/key_catalog.hpp"

namespace arm {

const NumberRule kFinite{[](double v) { return std::isfinite(v); }, "a finite number"};
const NumberRule kPositive{[](double v) { return std::isfinite(v) && v > 0.0; }, "a positive number"};
const NumberRule kNonNegative{[](double v) { return std::isfinite(v) && v >= 0.0; }, "a number >= 0"};

std::string show(const toml::node& node) {
  std::ostringstream out;
  if (const auto* s = node.as_string()) {
    out << '"' << s->get() << '"';
  } else if (const auto* a = node.as_array()) {
    out << *a;
  } else if (node.is_table()) {
    out << "a table";
  } else if (const auto* f = node.as_floating_point()) {
    char text[32];
    const auto end = std::to_chars(text, text + sizeof text, f->get()).ptr;  // shortest exact form: -0.2
    const std::string_view shown(text, static_cast<size_t>(end - text));
    out << shown;
    if (shown.find_first_of(".eEni") == std::string_view::npos) out << ".0";  // 0.0, not 0: it was a float
  } else {
    node.visit([&out](const auto& value) { out << value; });
  }
  return out.str();
}

void TableReader::fail(const std::string& key, const toml::node& node, const std::string& expected) {
  throw ConfigError("config key '" + key + "': expected " + expected + ", got " + show(node));
}

TableReader TableReader::section(const std::string& key) {
  const toml::node* node = lookup(key);
  if (node == nullptr) return TableReader(nullptr, name(key), catalog_);
  if (!node->is_table()) fail(name(key), *node, "a table");
  return TableReader(node->as_table(), name(key), catalog_);
}

void TableReader::number(const std::string& key, double& out, const NumberRule& rule) {
  const toml::node* node = find(key);
  if (node == nullptr) return;
  out = toNumber(name(key), *node, rule);
}

void TableReader::integer(const std::string& key, int& out, int min, int max) {
  const toml::node* node = find(key);
  if (node == nullptr) return;
  const auto* value = node->as_integer();
  const std::string range = "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (value == nullptr || value->get() < min || value->get() > max) fail(name(key), *node, range);
  out = static_cast<int>(value->get());
}

void TableReader::numbers(const std::string& key, double* out, int count, const NumberRule& rule) {
  const toml::node* node = find(key);
  if (node == nullptr) return;
  const auto* array = node->as_array();
  const std::string what = "an array of " + std::to_string(count) + " numbers, each " + rule.expected;
  if (array == nullptr || array->size() != static_cast<size_t>(count)) fail(name(key), *node, what);
  for (int i = 0; i < count; ++i) {
    out[i] = toNumber(name(key) + "[" + std::to_string(i) + "]", *array->get(static_cast<size_t>(i)), rule);
  }
}

void TableReader::joints(const std::string& key, JointVector& out, const NumberRule& rule) {
  numbers(key, out.data(), kNumJoints, rule);
}

void TableReader::joints(const std::string& key, std::array<double, kNumJoints>& out, const NumberRule& rule) {
  JointVector v(out[0], out[1], out[2]);
  joints(key, v, rule);
  out = {v[0], v[1], v[2]};
}

void TableReader::jointPoints(const std::string& key, std::array<double, kNumJoints>& x,
                              std::array<double, kNumJoints>& y, const NumberRule& x_rule, const NumberRule& y_rule) {
  const toml::node* node = find(key);
  if (node == nullptr) return;
  const auto* array = node->as_array();
  const std::string what = "an array of " + std::to_string(kNumJoints) + " entries, each a number x (" +
                           x_rule.expected + ") or a pair [x, y] (y " + y_rule.expected + ")";
  if (array == nullptr || array->size() != static_cast<size_t>(kNumJoints)) fail(name(key), *node, what);
  for (size_t i = 0; i < kNumJoints; ++i) {
    const std::string element = name(key) + "[" + std::to_string(i) + "]";
    const toml::node& entry = *array->get(i);
    const auto* pair = entry.as_array();
    if (pair == nullptr) {
      x[i] = toNumber(element, entry, x_rule);
      continue;
    }
    if (pair->size() != 2) fail(element, entry, "a number x or a pair [x, y]");
    x[i] = toNumber(element + "[0]", *pair->get(0), x_rule);
    y[i] = toNumber(element + "[1]", *pair->get(1), y_rule);
  }
}

void TableReader::integers(const std::string& key, std::array<int, kNumJoints>& out, bool (*accepts)(int64_t),
                           const std::string& expected) {
  const toml::node* node = find(key);
  if (node == nullptr) return;
  const auto* array = node->as_array();
  const std::string what = "an array of " + std::to_string(kNumJoints) + " integers, each " + expected;
  if (array == nullptr || array->size() != static_cast<size_t>(kNumJoints)) fail(name(key), *node, what);
  for (int i = 0; i < kNumJoints; ++i) {
    const toml::node& element = *array->get(static_cast<size_t>(i));
    const auto* value = element.as_integer();
    if (value == nullptr || !accepts(value->get())) fail(name(key) + "[" + std::to_string(i) + "]", element, expected);
    out[static_cast<size_t>(i)] = static_cast<int>(value->get());
  }
}

void TableReader::texts(const std::string& key, std::array<std::string, kNumJoints>& out,
                        bool (*accepts)(const std::string&), const std::string& expected) {
  const toml::node* node = find(key);
  if (node == nullptr) return;
  const auto* array = node->as_array();
  const std::string what = "an array of " + std::to_string(kNumJoints) + " strings, each " + expected;
  if (array == nullptr || array->size() != static_cast<size_t>(kNumJoints)) fail(name(key), *node, what);
  for (int i = 0; i < kNumJoints; ++i) {
    const toml::node& element = *array->get(static_cast<size_t>(i));
    const auto* value = element.as_string();
    if (value == nullptr || !accepts(value->get())) fail(name(key) + "[" + std::to_string(i) + "]", element, expected);
    out[static_cast<size_t>(i)] = value->get();
  }
}

void TableReader::flag(const std::string& key, bool& out) {
  const toml::node* node = find(key);
  if (node == nullptr) return;
  if (!node->is_boolean()) fail(name(key), *node, "true or false");
  out = node->as_boolean()->get();
}

void TableReader::text(const std::string& key, std::string& out) {
  const toml::node* node = find(key);
  if (node == nullptr) return;
  if (!node->is_string()) fail(name(key), *node, "a string");
  out = node->as_string()->get();
}

std::string TableReader::renamed(const std::string& key, const std::string& old_key) {
  if (catalog_ != nullptr) catalog_->renamed.push_back({name(old_key), name(key)});
  const toml::node* old_node = lookup(old_key);
  if (old_node == nullptr) return key;
  if (const toml::node* node = lookup(key)) {
    throw ConfigError("config keys '" + name(key) + "' (" + show(*node) + ") and '" + name(old_key) + "' (" +
                      show(*old_node) + ") are one setting: give only '" + name(key) + "' ('" + name(old_key) +
                      "' is its deprecated spelling)");
  }
  spdlog::warn("config key '{}' is deprecated: use '{}' (the old spelling goes in the next release)", name(old_key),
               name(key));
  return old_key;
}

void TableReader::moved(const std::string& key, const std::string& new_key) {
  const toml::node* node = lookup(key);
  if (node == nullptr) return;
  throw ConfigError("config key '" + name(key) + "' (value " + show(*node) + ") has moved: it is now '" + new_key +
                    "'");
}

void TableReader::rejectUnknownKeys() const {
  if (table_ == nullptr) return;
  for (const auto& [key, node] : *table_) {
    const std::string k(key.str());
    if (used_.count(k) == 0) {
      throw ConfigError("config key '" + name(k) + "' is not a known setting (value " + show(node) + ")");
    }
  }
}

const toml::node* TableReader::find(const std::string& key) {
  if (catalog_ != nullptr) catalog_->accepted.push_back(name(key));
  return lookup(key);
}

const toml::node* TableReader::lookup(const std::string& key) {
  used_.insert(key);
  return table_ == nullptr ? nullptr : table_->get(key);
}

double TableReader::toNumber(const std::string& key, const toml::node& node, const NumberRule& rule) {
  double value = 0.0;
  if (const auto* i = node.as_integer()) {
    value = static_cast<double>(i->get());
  } else if (const auto* f = node.as_floating_point()) {
    value = f->get();
  } else {
    fail(key, node, rule.expected);
  }
  if (!rule.accepts(value)) fail(key, node, rule.expected);
  return value;
}

}  // namespace arm
