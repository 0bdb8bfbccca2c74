// armctl identify --out: the config the user started from with the identified rigid body in place of its
// [dynamics]: it loads, every other setting is as before, the identified parameters come back to the last digit,
// and a log written by armctl reads back event for event.
#include "identified_config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "arm_config/config.hpp"
#include "lcm_log_writer.hpp"
#include "log_reader.hpp"

namespace arm::armctl {
namespace {

std::string fileText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

RigidBodyParams identifiedArm(const RigidBodyParams& shape) {
  RigidBodyParams p = shape;
  p.links = {RigidLink{0.83, 0.1234567890123, 0.0021, 0.0071}, RigidLink{0.61, 0.18, 0.0011, -0.004},
             RigidLink{0.37, 0.0123, 1.7e-5, 0.0009}};
  p.armature_kg_m2 = {0.0, 2.5e-4, 1.25e-5};
  p.viscous_Nm_s_rad = {0.041, 0.029, 0.0007};
  p.coulomb_Nm = {0.031, 0.017, 0.0004};
  return p;
}

TEST(IdentifiedConfig, ReplacesOnlyTheDynamicsAndLoads) {
  for (const std::string path : {ARM_PHYSICAL_CONFIG, ARM_LECTURE_CONFIG}) {
    SCOPED_TRACE(path);
    const std::string original = fileText(path);
    const SystemConfig before = parseConfig(original, path);
    const RigidBodyParams identified = identifiedArm(before.dynamics.rigid_body);
    const std::string text =
        identifiedConfigText(original, identified, before.dynamics.substeps, {"identified by a test", "cond 42"});
    const SystemConfig after = parseConfig(text, "identified");
    EXPECT_EQ(after.dynamics.model, DynamicsModelKind::RigidBody);
    const RigidBodyParams& r = after.dynamics.rigid_body;
    for (size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(r.links[k].mass_kg, identified.links[k].mass_kg);
      EXPECT_EQ(r.links[k].com_m, identified.links[k].com_m);
      EXPECT_EQ(r.links[k].com_y_m, identified.links[k].com_y_m);
      EXPECT_EQ(r.links[k].inertia_kg_m2, identified.links[k].inertia_kg_m2);
    }
    EXPECT_EQ(r.armature_kg_m2, identified.armature_kg_m2);
    EXPECT_EQ(r.viscous_Nm_s_rad, identified.viscous_Nm_s_rad);
    EXPECT_EQ(r.coulomb_Nm, identified.coulomb_Nm);
    EXPECT_EQ(r.coulomb_smoothing_rad_s, before.dynamics.rigid_body.coulomb_smoothing_rad_s);
    EXPECT_EQ(after.dynamics.substeps, before.dynamics.substeps);
    // The rest of the file as it was: its comments, and every setting.
    EXPECT_NE(text.find("# identified by a test\n# cond 42\n[dynamics]\n"), std::string::npos);
    EXPECT_EQ(withoutDynamicsTables(text), withoutDynamicsTables(original) + "\n# identified by a test\n# cond 42\n");
    EXPECT_EQ(after.controller.law, before.controller.law);
    EXPECT_EQ(after.limits.max_rad, before.limits.max_rad);
    EXPECT_EQ(after.plant.torque_limit_Nm, before.plant.torque_limit_Nm);
    EXPECT_EQ(after.lcm.url, before.lcm.url);
  }
}

TEST(IdentifiedConfig, RootLevelDynamicsKeysGoToo) {
  const std::string original = "dynamics.model = \"seed\"\n[arm]\ntcp_offset_m = 0.01\n[dynamics.seed]\ndamping = 0.1\n";
  EXPECT_EQ(withoutDynamicsTables(original), "[arm]\ntcp_offset_m = 0.01\n");
  const RigidBodyParams identified = identifiedArm(parseConfig(original, "t").dynamics.rigid_body);
  const SystemConfig after = parseConfig(identifiedConfigText(original, identified, 4, {}), "identified");
  EXPECT_EQ(after.dynamics.model, DynamicsModelKind::RigidBody);
  EXPECT_EQ(after.geometry.tcp_offset_m, 0.01);
}

TEST(LcmLogWriter, WritesWhatLcmsReaderReadsBack) {
  const std::string path = (std::filesystem::temp_directory_path() / "lcm_log_writer_test.lcmlog").string();
  {
    LcmLogWriter log(path);
    const uint8_t a[] = {1, 2, 3};
    const uint8_t b[] = {9};
    log.write(1000, "ARM_STATE", a, sizeof a);
    log.write(2000, "ARM_EXCITATION", b, sizeof b);
  }
  LcmLogReader reader(path);
  auto first = reader.next();
  ASSERT_TRUE(first);
  EXPECT_EQ(first->timestamp_us, 1000);
  EXPECT_EQ(first->channel, "ARM_STATE");
  EXPECT_EQ(first->size, 3u);
  auto second = reader.next();
  ASSERT_TRUE(second);
  EXPECT_EQ(second->channel, "ARM_EXCITATION");
  EXPECT_EQ(second->data[0], 9);
  EXPECT_FALSE(reader.next());
  std::filesystem::remove(path);
}

TEST(LcmLogWriter, AFileThatCannotBeCreatedIsNamed) {
  EXPECT_THROW(LcmLogWriter("/nonexistent-dir/x.lcmlog"), std::runtime_error);
}

}  // namespace
}  // namespace arm::armctl
