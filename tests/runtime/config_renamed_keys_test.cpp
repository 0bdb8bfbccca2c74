// Keys renamed so that each limit has one spelling: the old spelling still works for one release, with a
// warning that names the old and the new key; both spellings at once are refused.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "arm_config/config.hpp"
#include "captured_log.hpp"
#include "config/key_catalog.hpp"
#include "config_test_support.hpp"

namespace arm {
namespace {

using test::CapturedLog;

struct Rename {
  std::string section;
  std::string old_key;
  std::string key;
  std::string value;  // TOML, not the default
  std::string field;  // the SystemConfig field both spellings set
  std::string new_value = "";  // the new spelling's value, when its type changed; else `value`
};

const std::vector<Rename> kRenames = {
    {"arm", "joint_velocity_max_rad_s", "joint_velocity_limit_rad_s", "[3.0, 3.5, 5.0]", "limits.velocity_max_rad_s"},
    {"controller", "torque_max_Nm", "torque_limit_Nm", "[7.0, 8.0, 9.0]",
     "controller.joint_control.velocity.torque_max_Nm"},
    {"controller", "velocity_max_rad_s", "velocity_limit_rad_s", "[1.5, 2.5, 3.5]",
     "controller.joint_control.velocity_max_rad_s"},
    {"can", "torque_limits_Nm", "torque_limit_Nm", "[10.0, 11.0, 2.0]", "can.torque_limits_Nm"},
    {"realtime", "enabled", "mode", "true", "realtime.mode", "\"on\""},  // the flag became a choice
};

std::string dotted(const Rename& r, const std::string& key) { return r.section + "." + key; }
std::string line(const Rename& r, const std::string& key) {
  const std::string& value = key == r.key && !r.new_value.empty() ? r.new_value : r.value;
  return "[" + r.section + "]\n" + key + " = " + value;
}

TEST(ConfigRenamedKeys, AreTheOnesTheReaderKnows) {
  std::vector<std::pair<std::string, std::string>> known, tested;
  for (const RenamedKey& r : listConfigKeys().renamed) known.emplace_back(r.old_key, r.key);
  for (const Rename& r : kRenames) tested.emplace_back(dotted(r, r.old_key), dotted(r, r.key));
  EXPECT_EQ(known, tested);
}

TEST(ConfigRenamedKeys, NewSpellingSetsTheFieldWithoutAWarning) {
  for (const Rename& r : kRenames) {
    SCOPED_TRACE(dotted(r, r.key));
    CapturedLog log;
    const SystemConfig c = parseConfig(line(r, r.key), "new.toml");
    EXPECT_EQ(differences(c, defaults()), std::set<std::string>{r.field}) << joined(differences(c, defaults()));
    EXPECT_EQ(log.lines(), std::vector<std::string>{});
  }
}

TEST(ConfigRenamedKeys, OldSpellingGivesTheSameValueAndAWarningNamingBothKeys) {
  for (const Rename& r : kRenames) {
    SCOPED_TRACE(dotted(r, r.old_key));
    CapturedLog log;
    const SystemConfig old_spelling = parseConfig(line(r, r.old_key), "old.toml");
    const std::vector<std::string> warnings = log.lines();
    EXPECT_EQ(differences(old_spelling, parseConfig(line(r, r.key), "new.toml")), std::set<std::string>{});
    EXPECT_EQ(differences(old_spelling, defaults()), std::set<std::string>{r.field});
    ASSERT_EQ(warnings.size(), 1u) << ::testing::PrintToString(warnings);
    const std::string expected =
        "warning: config key '" + dotted(r, r.old_key) + "' is deprecated: use '" + dotted(r, r.key) + "'";
    EXPECT_EQ(warnings[0].rfind(expected, 0), 0u) << warnings[0];
  }
}

TEST(ConfigRenamedKeys, OldSpellingWorksFromSetToo) {
  CapturedLog log;
  const SystemConfig c = parseConfig("", "defaults", {"controller.torque_max_Nm = [3.5, 2.5, 0.15]"});
  EXPECT_EQ(c.controller.joint_control.velocity.torque_max_Nm, JointVector(3.5, 2.5, 0.15));
  ASSERT_EQ(log.lines().size(), 1u);
  EXPECT_NE(log.lines()[0].find("'controller.torque_max_Nm' is deprecated"), std::string::npos) << log.lines()[0];
}

TEST(ConfigRenamedKeys, ErrorsInAnOldSpellingNameTheKeyAsWritten) {
  CapturedLog log;
  const std::string message = configError("[controller]\ntorque_max_Nm = [20.0, 0.0, 20.0]");
  EXPECT_NE(message.find("'controller.torque_max_Nm[1]'"), std::string::npos) << message;
}

TEST(ConfigRenamedKeys, BothSpellingsAtOnceAreRefused) {
  for (const Rename& r : kRenames) {
    SCOPED_TRACE(dotted(r, r.key));
    const std::string both = "[" + r.section + "]\n" + r.key + " = " + r.value + "\n" + r.old_key + " = " + r.value;
    const std::string message = configError(both);
    const std::string first_value = r.value.substr(1, r.value.find(',') - 1);  // both values are shown
    for (const std::string& part : {"'" + dotted(r, r.key) + "'", "'" + dotted(r, r.old_key) + "'",
                                    "give only '" + dotted(r, r.key) + "'", first_value}) {
      EXPECT_NE(message.find(part), std::string::npos) << "missing \"" << part << "\" in: " << message;
    }
  }
  // A file with the old spelling and a --set with the new one is two spellings too: say which to keep.
  const std::string mixed = configError("[can]\ntorque_limits_Nm = [1.0, 1.0, 1.0]", {"can.torque_limit_Nm = [2, 2, 2]"});
  EXPECT_NE(mixed.find("give only 'can.torque_limit_Nm'"), std::string::npos) << mixed;
}

}  // namespace
}  // namespace arm
