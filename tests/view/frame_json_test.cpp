// The JSON the view sends its pages: the greeting, and a frame built from real messages.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <vector>

#include "arm_math/kinematics.hpp"
#include "frame_json.hpp"

namespace arm::view {
namespace {

using nlohmann::json;
constexpr int64_t kSecond = 1'000'000'000;

template <class Message>
std::vector<uint8_t> encode(const Message& m) {
  std::vector<uint8_t> bytes(static_cast<size_t>(m.getEncodedSize()));
  m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

arm::joint_state_t stateAt(const std::vector<double>& q) {
  arm::joint_state_t s{};
  s.utime = 1'000'000;
  s.seq = 7;
  s.command_seq = 6;
  s.num_joints = 3;
  s.position = q;
  s.velocity = {0.1, -0.2, 0.3};
  s.torque = {1.5, -0.5, 0.05};
  return s;
}

arm::controller_status_t controllerStatus() {
  arm::controller_status_t s{};
  s.utime = 1'000'000;
  s.mode = "moving";
  s.message = "straight line in (x, y, alpha), elbow up";
  s.target_type = arm::controller_status_t::TARGET_POSE;
  s.target_utime = 42;
  s.target_pose[0] = 0.25;
  s.target_pose[1] = 0.15;
  s.target_elbow = arm::pose_target_t::ELBOW_UP;
  s.num_joints = 3;
  s.target_q = {1.0, -1.5, 0.5};
  s.q_ref = {0.3, -0.4, 0.1};
  s.q = {0.2, -0.3, 0.1};
  s.q_error = {0.1, -0.1, 0.0};
  s.torque = {2.0, 1.0, 0.1};
  s.external_torque = {0.0, 0.0, 0.0};
  s.trajectory_progress = 0.4;
  s.motion_state = "pausing";
  s.speed_override = 0.25;
  s.speed_rate = 0.1;
  s.path_space = arm::controller_status_t::PATH_POSE;
  s.path_start[0] = 0.4;
  s.path_goal[0] = 0.25;
  s.path_goal[1] = 0.15;
  s.last_rejected_utime = 41;
  s.last_rejection = "wrist at 0.512 m is beyond the reach of 0.400 m";
  return s;
}

struct FrameJson : ::testing::Test {
  ViewSettings settings;
  ArmSnapshot snapshot;
  FrameJson() {
    settings.geometry.link_lengths_m = {0.3, 0.2, 0.02};
    settings.geometry.tcp_offset_m = 0.05;
  }
  json frame(int64_t now_ns, SentTarget sent = {}) { return json::parse(frameJson(snapshot, settings, sent, 1, now_ns)); }
};

TEST_F(FrameJson, TheGreetingGivesTheGeometryAndWhetherThePageMaySend) {
  settings.control = true;
  settings.channel_prefix = "LEFT_";
  const json hello = json::parse(greetingJson(settings));
  EXPECT_EQ(hello["type"], "hello");
  EXPECT_DOUBLE_EQ(hello["link_lengths_m"][0].get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(hello["wrist_reach_m"].get<double>(), 0.5);
  EXPECT_NEAR(hello["inner_reach_m"].get<double>(), 0.1, 1e-15);
  EXPECT_DOUBLE_EQ(hello["tool_reach_m"].get<double>(), 0.55);
  EXPECT_EQ(hello["control"], true);
  EXPECT_EQ(hello["channels"]["state"], "LEFT_ARM_STATE");
  EXPECT_EQ(hello["channels"]["pose_target"], "LEFT_ARM_TARGET");
  EXPECT_DOUBLE_EQ(hello["joint_min_rad"][0].get<double>(), -M_PI);
}

TEST_F(FrameJson, BeforeAnyMessageEveryPartIsNull) {
  const json f = frame(kSecond);
  EXPECT_EQ(f["type"], "frame");
  for (const char* part : {"state", "controller", "plant", "bridge", "last_target", "sent_target"}) {
    EXPECT_TRUE(f[part].is_null()) << part;
  }
}

TEST_F(FrameJson, TheStateIsDrawnWithTheArmsOwnKinematics) {
  const std::vector<double> q{0.3, -0.7, 0.2};
  const auto bytes = encode(stateAt(q));
  snapshot.onState(bytes.data(), bytes.size(), 10 * kSecond);
  const json s = frame(10 * kSecond + kSecond / 4)["state"];
  EXPECT_DOUBLE_EQ(s["age_s"].get<double>(), 0.25);
  EXPECT_EQ(s["seq"], 7);
  EXPECT_EQ(s["followed"], true);
  EXPECT_EQ(s["reflex_hold"], false);
  EXPECT_DOUBLE_EQ(s["q"][1].get<double>(), -0.7);
  EXPECT_DOUBLE_EQ(s["tau"][0].get<double>(), 1.5);
  const ArmPoints p = armPoints(settings.geometry, JointVector(q[0], q[1], q[2]));
  EXPECT_DOUBLE_EQ(s["points"][1][0].get<double>(), p.elbow.x());
  EXPECT_DOUBLE_EQ(s["points"][2][1].get<double>(), p.wrist.y());
  EXPECT_DOUBLE_EQ(s["points"][3][0].get<double>(), p.tool.x());
  // By hand: L1 c1 + L2 c12 + d c123.
  EXPECT_NEAR(s["tool"][0].get<double>(), 0.3 * std::cos(0.3) + 0.2 * std::cos(-0.4) + 0.05 * std::cos(-0.2), 1e-15);
  EXPECT_NEAR(s["tool"][2].get<double>(), -0.2, 1e-15);
}

TEST_F(FrameJson, TheControllerGivesTargetReferenceAndTheLineFollowed) {
  const auto bytes = encode(controllerStatus());
  snapshot.onControllerStatus(bytes.data(), bytes.size(), kSecond);
  const json c = frame(kSecond)["controller"];
  EXPECT_EQ(c["mode"], "moving");
  EXPECT_EQ(c["target_type"], "pose");
  EXPECT_EQ(c["target_elbow"], "up");
  EXPECT_EQ(c["target_utime"], 42);
  EXPECT_DOUBLE_EQ(c["progress"].get<double>(), 0.4);
  EXPECT_EQ(c["motion_state"], "pausing");
  EXPECT_EQ(c["program_moves"], 0);
  EXPECT_DOUBLE_EQ(c["speed_override"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(c["speed_rate"].get<double>(), 0.1);
  EXPECT_EQ(c["last_rejected_utime"], 41);
  EXPECT_EQ(c["last_rejection"], "wrist at 0.512 m is beyond the reach of 0.400 m");
  const Pose2d ref = forwardKinematics(settings.geometry, JointVector(0.3, -0.4, 0.1));
  EXPECT_DOUBLE_EQ(c["reference_pose"][0].get<double>(), ref.x);
  EXPECT_DOUBLE_EQ(c["reference_points"][3][1].get<double>(), ref.y);
  ASSERT_EQ(c["path"].size(), 2u);  // a straight line in (x, y): its two ends
  EXPECT_DOUBLE_EQ(c["path"][0][0].get<double>(), 0.4);
  EXPECT_DOUBLE_EQ(c["path"][1][1].get<double>(), 0.15);
}

TEST_F(FrameJson, ALatchedReflexGivesItsNameJointValueThresholdUnitAndTheExternalTorque) {
  arm::controller_status_t s = controllerStatus();
  EXPECT_TRUE(frame(kSecond)["controller"].is_null());
  auto bytes = encode(s);
  snapshot.onControllerStatus(bytes.data(), bytes.size(), kSecond);
  EXPECT_TRUE(frame(kSecond)["controller"]["reflex"].is_null()) << "none latched";
  s.mode = "fault";
  s.reflex = "collision";
  s.reflex_joint = 2;
  s.reflex_value = -7.25;
  s.reflex_threshold = -5.0;
  s.reflex_reaction = "float";
  s.reflex_unit = "N m";
  s.reflex_utime = 99;
  s.contact = 1;
  s.external_torque = {0.5, -7.25, 0.01};
  bytes = encode(s);
  snapshot.onControllerStatus(bytes.data(), bytes.size(), 2 * kSecond);
  const json c = frame(2 * kSecond)["controller"];
  EXPECT_EQ(c["reflex"]["name"], "collision");
  EXPECT_EQ(c["reflex"]["joint"], 2);
  EXPECT_DOUBLE_EQ(c["reflex"]["value"].get<double>(), -7.25);
  EXPECT_DOUBLE_EQ(c["reflex"]["threshold"].get<double>(), -5.0);
  EXPECT_EQ(c["reflex"]["unit"], "N m");
  EXPECT_EQ(c["reflex"]["reaction"], "float");
  EXPECT_EQ(c["reflex"]["utime"], 99);
  EXPECT_EQ(c["contact"], true);
  EXPECT_DOUBLE_EQ(c["external_torque"][1].get<double>(), -7.25);
}

TEST_F(FrameJson, ALineInJointSpaceIsDrawnAsTheCurveTheToolFollows) {
  arm::controller_status_t s = controllerStatus();
  s.path_space = arm::controller_status_t::PATH_JOINT;
  for (int i = 0; i < 3; ++i) s.path_start[i] = 0.0;
  s.path_goal[0] = 1.0;  // joint 1 alone: the tool moves on a circle of radius L1 + L2 + d
  s.path_goal[1] = 0.0;
  s.path_goal[2] = 0.0;
  const auto bytes = encode(s);
  snapshot.onControllerStatus(bytes.data(), bytes.size(), kSecond);
  const json path = frame(kSecond)["controller"]["path"];
  ASSERT_EQ(path.size(), 33u);
  for (const auto& p : path) EXPECT_NEAR(std::hypot(p[0].get<double>(), p[1].get<double>()), 0.55, 1e-12);
  EXPECT_NEAR(path.back()[0].get<double>(), 0.55 * std::cos(1.0), 1e-12);
}

TEST_F(FrameJson, AProgramsArcIsDrawnAsItsCircle) {
  arm::controller_status_t s = controllerStatus();
  s.target_type = arm::controller_status_t::TARGET_PROGRAM;
  s.path_space = arm::controller_status_t::PATH_POSE;
  s.path_start[0] = 0.3;  // a quarter circle of radius 0.3 about the base, through 45 degrees
  s.path_start[1] = 0.0;
  s.path_goal[0] = 0.0;
  s.path_goal[1] = 0.3;
  s.path_curved = 1;
  s.path_mid[0] = s.path_mid[1] = 0.3 * std::sqrt(0.5);
  const auto bytes = encode(s);
  snapshot.onControllerStatus(bytes.data(), bytes.size(), kSecond);
  const json c = frame(kSecond)["controller"];
  EXPECT_EQ(c["target_type"], "program");
  const json path = c["path"];
  ASSERT_EQ(path.size(), 25u);
  for (const auto& p : path) EXPECT_NEAR(std::hypot(p[0].get<double>(), p[1].get<double>()), 0.3, 1e-12);
  EXPECT_NEAR(path.back()[1].get<double>(), 0.3, 1e-12);
}

TEST_F(FrameJson, BadBytesChangeNothingAndAreCounted) {
  const auto good = encode(stateAt({0.1, 0.2, 0.3}));
  snapshot.onState(good.data(), good.size(), kSecond);
  auto nan = stateAt({NAN, 0.2, 0.3});
  const auto nan_bytes = encode(nan);
  snapshot.onState(nan_bytes.data(), nan_bytes.size(), 2 * kSecond);
  const std::vector<uint8_t> garbage(40, 0xff);
  snapshot.onState(garbage.data(), garbage.size(), 2 * kSecond);
  snapshot.onControllerStatus(garbage.data(), garbage.size(), 2 * kSecond);
  auto two_joints = stateAt({0.1, 0.2});
  two_joints.num_joints = 2;
  two_joints.velocity.resize(2);
  two_joints.torque.resize(2);
  const auto short_bytes = encode(two_joints);
  snapshot.onState(short_bytes.data(), short_bytes.size(), 2 * kSecond);
  EXPECT_EQ(snapshot.dropped, 4);
  const json f = frame(3 * kSecond);
  EXPECT_DOUBLE_EQ(f["state"]["q"][0].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(f["state"]["age_s"].get<double>(), 2.0);  // the good state's age: the view shows it stale
  EXPECT_EQ(f["dropped_messages"], 4);
}

TEST_F(FrameJson, AHostileStatusStringStillMakesValidJson) {
  arm::controller_status_t s = controllerStatus();
  s.message = "bad \xff\xfe bytes \"quoted\" </script>";
  const auto bytes = encode(s);
  snapshot.onControllerStatus(bytes.data(), bytes.size(), kSecond);
  const json c = frame(kSecond)["controller"];
  const std::string message = c["message"];
  EXPECT_NE(message.find("\xef\xbf\xbd"), std::string::npos);  // U+FFFD in place of the invalid bytes
  EXPECT_NE(message.find("\"quoted\""), std::string::npos);
}

TEST_F(FrameJson, TheNewestTargetOnEitherChannel) {
  arm::pose_target_t pose{};
  pose.utime = 5;
  pose.x = 0.2;
  pose.y = 0.1;
  pose.elbow = arm::pose_target_t::ELBOW_DOWN;
  const auto pose_bytes = encode(pose);
  snapshot.onPoseTarget(pose_bytes.data(), pose_bytes.size(), kSecond);
  EXPECT_EQ(frame(kSecond)["last_target"]["kind"], "pose");
  EXPECT_EQ(frame(kSecond)["last_target"]["elbow"], "down");
  arm::joint_target_t joints{};
  joints.utime = 6;
  joints.num_joints = 3;
  joints.position = {0.1, 0.2, 0.3};
  const auto joint_bytes = encode(joints);
  snapshot.onJointTarget(joint_bytes.data(), joint_bytes.size(), 2 * kSecond);
  const json t = frame(2 * kSecond)["last_target"];
  EXPECT_EQ(t["kind"], "joint");
  EXPECT_DOUBLE_EQ(t["q"][2].get<double>(), 0.3);
}

TEST_F(FrameJson, TheTargetTheViewSentAndWhetherItWasAnswered) {
  const json f = frame(kSecond, {123, true, false});
  EXPECT_EQ(f["sent_target"]["id"], 123);
  EXPECT_EQ(f["sent_target"]["acknowledged"], true);
  EXPECT_EQ(f["sent_target"]["given_up"], false);
}

}  // namespace
}  // namespace arm::view
