// What a page may ask: parsed and checked, every refusal naming the field.
#include <gtest/gtest.h>

#include <string>

#include "page_requests.hpp"

namespace arm::view {
namespace {

std::string errorOf(const std::string& text) {
  const PageRequest r = parsePageRequest(text);
  const auto* bad = std::get_if<BadRequest>(&r);
  return bad ? bad->error : "";
}

TEST(PageRequests, APoseTargetWithItsElbow) {
  const PageRequest r = parsePageRequest(R"({"type":"pose_target","x":0.25,"y":-0.15,"alpha":0.5,"elbow":"down"})");
  const auto* pose = std::get_if<PoseRequest>(&r);
  ASSERT_NE(pose, nullptr);
  EXPECT_DOUBLE_EQ(pose->x, 0.25);
  EXPECT_DOUBLE_EQ(pose->y, -0.15);
  EXPECT_DOUBLE_EQ(pose->alpha, 0.5);
  EXPECT_EQ(pose->elbow, arm::pose_target_t::ELBOW_DOWN);
  const PageRequest nearest = parsePageRequest(R"({"type":"pose_target","x":0,"y":0.3,"alpha":1,"elbow":"nearest"})");
  ASSERT_TRUE(std::holds_alternative<PoseRequest>(nearest));
  EXPECT_EQ(std::get<PoseRequest>(nearest).elbow, arm::pose_target_t::ELBOW_NEAREST);
}

TEST(PageRequests, WithoutAnElbowTheControllersDefault) {
  const PageRequest r = parsePageRequest(R"({"type":"pose_target","x":1,"y":2,"alpha":3})");
  ASSERT_TRUE(std::holds_alternative<PoseRequest>(r));
  EXPECT_EQ(std::get<PoseRequest>(r).elbow, arm::pose_target_t::ELBOW_DEFAULT);
}

TEST(PageRequests, AJointTarget) {
  const PageRequest r = parsePageRequest(R"({"type":"joint_target","q":[0.1,-0.2,3]})");
  const auto* joints = std::get_if<JointRequest>(&r);
  ASSERT_NE(joints, nullptr);
  EXPECT_DOUBLE_EQ(joints->q[0], 0.1);
  EXPECT_DOUBLE_EQ(joints->q[1], -0.2);
  EXPECT_DOUBLE_EQ(joints->q[2], 3.0);
}

TEST(PageRequests, RefusesWhatIsNotARequestNamingTheField) {
  EXPECT_NE(errorOf("not json").find("JSON object"), std::string::npos);
  EXPECT_NE(errorOf("[1,2]").find("JSON object"), std::string::npos);
  EXPECT_NE(errorOf(R"({"type":"fly"})").find("unknown request type 'fly'"), std::string::npos);
  EXPECT_NE(errorOf(R"({"x":1})").find("unknown request type"), std::string::npos);
  EXPECT_NE(errorOf(R"({"type":"pose_target","x":"1","y":0,"alpha":0})").find("'x' must be a number"), std::string::npos);
  EXPECT_NE(errorOf(R"({"type":"pose_target","x":0,"alpha":0})").find("'y'"), std::string::npos);
  EXPECT_NE(errorOf(R"({"type":"pose_target","x":0,"y":0,"alpha":1e300})").find("'alpha'"), std::string::npos);
  EXPECT_NE(errorOf(R"({"type":"pose_target","x":0,"y":0,"alpha":0,"elbow":"sideways"})").find("'elbow'"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"type":"joint_target","q":[1,2]})").find("array of 3"), std::string::npos);
  EXPECT_NE(errorOf(R"({"type":"joint_target","q":[1,2,3,4]})").find("array of 3"), std::string::npos);
  EXPECT_NE(errorOf(R"({"type":"joint_target","q":[1,null,3]})").find("q[1]"), std::string::npos);
  EXPECT_NE(errorOf(R"({"type":"joint_target","q":[1,2,1e9]})").find("q[2]"), std::string::npos);
}

TEST(PageRequests, RefusesAnOversizedOrDeeplyNestedRequest) {
  EXPECT_NE(errorOf(std::string(kMaxRequestBytes + 1, ' ')).find("at most"), std::string::npos);
  const std::string nested = std::string(2000, '[') + std::string(2000, ']');
  EXPECT_FALSE(errorOf(nested).empty());
}

}  // namespace
}  // namespace arm::view
