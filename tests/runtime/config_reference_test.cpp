// docs/configuration.md against the code: every key the reader accepts has a row, every row is a key the
// reader accepts, each documented default is the built-in one, and the units agree with the key names.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "arm_config/config.hpp"
#include "config/key_catalog.hpp"
#include "config_test_support.hpp"

#ifndef ARM_CONFIG_REFERENCE
#error "ARM_CONFIG_REFERENCE must be the path of docs/configuration.md"
#endif

namespace arm {
namespace {

constexpr const char* kRenamedHeading = "## Renamed keys";

struct Row {
  int line = 0;
  std::vector<std::string> cells;  // trimmed, backticks kept
};

struct Reference {
  std::vector<Row> keys;     // the key tables: key, default, unit, meaning
  std::vector<Row> renamed;  // the renamed-keys table: old key, new key
};

std::string trim(const std::string& s) {
  const size_t begin = s.find_first_not_of(' ');
  const size_t end = s.find_last_not_of(' ');
  return begin == std::string::npos ? "" : s.substr(begin, end - begin + 1);
}

// "`x`" -> "x"; anything else is returned as it is, and then fails the comparison that uses it.
std::string code(const std::string& cell) {
  return cell.size() >= 2 && cell.front() == '`' && cell.back() == '`' ? cell.substr(1, cell.size() - 2) : cell;
}

// The rows of the reference's tables whose first cell is code: the header and separator rows are not.
Reference readReference(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << "cannot open " << path;
  Reference out;
  bool in_renamed = false;
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    if (line.rfind("## ", 0) == 0) in_renamed = line == kRenamedHeading;
    if (line.rfind("| `", 0) != 0) continue;
    Row row{number, {}};
    std::istringstream cells(line.substr(1));
    for (std::string cell; std::getline(cells, cell, '|');) row.cells.push_back(trim(cell));
    (in_renamed ? out.renamed : out.keys).push_back(row);
  }
  return out;
}

const Reference& reference() {
  static const Reference r = readReference(ARM_CONFIG_REFERENCE);
  return r;
}

// Empty when `key = value` gives exactly the built-in defaults, else what went wrong.
std::string defaultMismatch(const std::string& key, const std::string& value) {
  try {
    const SystemConfig c = parseConfig("", "docs/configuration.md", {key + " = " + value});
    const std::set<std::string> changed = differences(c, defaults());
    return changed.empty() ? "" : "'" + key + " = " + value + "' is not the default: it changes " + joined(changed);
  } catch (const ConfigError& e) {
    return e.what();
  }
}

// The unit a key's name promises, longest suffix first; "" for a key whose name carries no unit.
std::string unitOfName(const std::string& key) {
  static const std::vector<std::pair<std::string, std::string>> suffixes = {
      {"_Nm_s_rad", "N·m·s/rad"}, {"_kg_m2", "kg·m²"}, {"_m_s2", "m/s²"}, {"_rad_s", "rad/s"},
      {"_Nm", "N·m"},             {"_rad", "rad"},     {"_ms", "ms"},     {"_us", "µs"},
      {"_hz", "Hz"},              {"_bps", "bit/s"},   {"_kg", "kg"},     {"_turns", "turns"},
      {"_ticks", "ticks"},        {"_N_s_m", "N·s/m"}, {"_N_m", "N/m"},   {"_per_s", "1/s"},
      {"_m", "m"},                {"_s", "s"}};
  for (const auto& [suffix, unit] : suffixes) {
    if (key.size() > suffix.size() && key.compare(key.size() - suffix.size(), suffix.size(), suffix) == 0) return unit;
  }
  return "";
}

TEST(ConfigReference, HasRowsOfFourCells) {
  ASSERT_GT(reference().keys.size(), 50u);
  for (const Row& row : reference().keys) EXPECT_EQ(row.cells.size(), 4u) << "line " << row.line;
  for (const Row& row : reference().renamed) EXPECT_EQ(row.cells.size(), 2u) << "line " << row.line;
}

TEST(ConfigReference, DocumentsEveryAcceptedKeyOnceAndNoOther) {
  std::set<std::string> accepted;
  for (const std::string& key : listConfigKeys().accepted) accepted.insert(key);
  std::map<std::string, int> documented;  // key -> line
  for (const Row& row : reference().keys) {
    const std::string key = code(row.cells.at(0));
    EXPECT_TRUE(documented.emplace(key, row.line).second) << "'" << key << "' documented twice, again at line "
                                                          << row.line;
  }
  for (const std::string& key : accepted) {
    EXPECT_EQ(documented.count(key), 1u) << "'" << key << "' is accepted but has no row in docs/configuration.md";
  }
  for (const auto& [key, line] : documented) {
    EXPECT_EQ(accepted.count(key), 1u) << "line " << line << ": '" << key << "' is not a key the reader accepts";
  }
}

TEST(ConfigReference, EveryDocumentedDefaultIsTheBuiltInOne) {
  for (const Row& row : reference().keys) {
    EXPECT_EQ(defaultMismatch(code(row.cells.at(0)), code(row.cells.at(1))), "") << "line " << row.line;
  }
}

TEST(ConfigReference, DefaultCheckSeesAWrongDefault) {
  EXPECT_EQ(defaultMismatch("loop.rate_hz", "1000"), "");
  EXPECT_NE(defaultMismatch("loop.rate_hz", "500.0").find("loop.rate_hz"), std::string::npos);
  EXPECT_NE(defaultMismatch("plant.torque_limit_Nm", "[20.0, 20.0, 2.0]").find("plant.torque_limit_Nm"),
            std::string::npos);
  EXPECT_NE(defaultMismatch("loop.speed_hz", "1000.0").find("not a known setting"), std::string::npos);
}

TEST(ConfigReference, UnitsAreTheOnesTheKeyNamesSay) {
  for (const Row& row : reference().keys) {
    const std::string key = code(row.cells.at(0));
    const std::string unit = unitOfName(key);
    if (!unit.empty()) {
      EXPECT_EQ(row.cells.at(2), unit) << "line " << row.line << ": " << key;
    }
    EXPECT_FALSE(row.cells.at(3).empty()) << "line " << row.line << ": " << key << " has no meaning";
  }
}

TEST(ConfigReference, ListsEveryRenamedKey) {
  std::vector<std::pair<std::string, std::string>> documented, known;
  for (const Row& row : reference().renamed) documented.emplace_back(code(row.cells.at(0)), code(row.cells.at(1)));
  for (const RenamedKey& r : listConfigKeys().renamed) known.emplace_back(r.old_key, r.key);
  EXPECT_EQ(documented, known);
}

// The defaults live in one place, the config structs: reading an empty file adds nothing of its own.
TEST(ConfigReference, BuiltInDefaultsAreTheStructsOwn) {
  EXPECT_EQ(differences(defaults(), SystemConfig{}), std::set<std::string>{})
      << joined(differences(defaults(), SystemConfig{}));
}

}  // namespace
}  // namespace arm
