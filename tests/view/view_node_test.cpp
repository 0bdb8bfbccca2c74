// The view's LCM side on an in-process bus (memq://): a page's request becomes a target on LCM, repeated until
// the controller's status names it, and a watching view publishes nothing.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <vector>

#include <unistd.h>

#include <filesystem>
#include <string>

#include "arm_lcm/status_checks.hpp"
#include "arm_signing/message_auth.hpp"
#include "view_node.hpp"

namespace arm::view {
namespace {

using nlohmann::json;
constexpr int64_t kTickStep_ns = 50'000'000;  // the view's frames come about this often

struct ViewNodeTest : ::testing::Test {
  ManualClock clock;
  LcmBus bus{"memq://"};
  std::vector<arm::pose_target_t> poses;
  std::vector<arm::joint_target_t> joints;

  ViewNodeTest() {
    bus.subscribe("ARM_TARGET", [this](const uint8_t* d, size_t n, int64_t) {
      arm::pose_target_t t;
      if (t.decode(d, 0, static_cast<int>(n)) == static_cast<int>(n)) poses.push_back(t);
    }, LcmBus::Delivery::Each);
    bus.subscribe("ARM_JOINT_TARGET", [this](const uint8_t* d, size_t n, int64_t) {
      arm::joint_target_t t;
      if (t.decode(d, 0, static_cast<int>(n)) == static_cast<int>(n)) joints.push_back(t);
    }, LcmBus::Delivery::Each);
  }
  static ViewSettings settings(bool control) {
    ViewSettings s;
    s.control = control;
    return s;
  }
  void drain() {
    while (bus.handleReady() > 0) {
    }
  }
  void publishControllerStatus(int64_t target_utime, int64_t rejected_utime) {
    arm::controller_status_t s{};
    s.utime = 1;
    s.mode = "moving";
    s.num_joints = 3;
    for (auto* v : {&s.target_q, &s.q_ref, &s.q, &s.q_error, &s.torque, &s.external_torque}) v->assign(3, 0.0);
    s.target_utime = target_utime;
    s.last_rejected_utime = rejected_utime;
    std::vector<uint8_t> bytes(static_cast<size_t>(s.getEncodedSize()));
    s.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    bus.publish("ARM_CONTROLLER_STATUS", bytes.data(), bytes.size());
  }
};

TEST_F(ViewNodeTest, AClickBecomesAPoseTargetOnLcm) {
  ViewNode node(settings(true), bus, clock);
  const json reply = json::parse(node.onPageMessage(R"({"type":"pose_target","x":0.25,"y":0.15,"alpha":0.1,"elbow":"up"})", 0));
  EXPECT_EQ(reply["ok"], true);
  drain();
  ASSERT_EQ(poses.size(), 1u);
  EXPECT_EQ(poses[0].utime, reply["id"].get<int64_t>());
  EXPECT_DOUBLE_EQ(poses[0].x, 0.25);
  EXPECT_DOUBLE_EQ(poses[0].y, 0.15);
  EXPECT_DOUBLE_EQ(poses[0].alpha, 0.1);
  EXPECT_EQ(poses[0].elbow, arm::pose_target_t::ELBOW_UP);
  EXPECT_EQ(node.counters().targets_sent, 1);
}

// With a key the view's targets go out signed, as armctl's do: a receiver with the key accepts the one it sent.
TEST_F(ViewNodeTest, WithAKeyItsTargetsAreSigned) {
  const std::string key = (std::filesystem::temp_directory_path() / ("arm-view-test-" + std::to_string(getpid()) + ".key")).string();
  std::filesystem::remove(key);
  writeNewKeyFile(key);
  SystemConfig config;
  config.security.key_file = key;
  authenticateBus(bus, config);
  MessageAuth receiver(config.security, signedChannels(Channels::withPrefix("")));  // a controller, started first
  std::vector<uint8_t> sent;
  bus.subscribe("ARM_TARGET", [&](const uint8_t* d, size_t n, int64_t) { sent.assign(d, d + n); }, LcmBus::Delivery::Each);
  ViewNode node(settings(true), bus, clock);
  node.onPageMessage(R"({"type":"pose_target","x":0.25,"y":0.15,"alpha":0.1,"elbow":"up"})", 0);
  drain();
  ASSERT_EQ(poses.size(), 1u) << "the bus's own check refused the view's signed target";
  ASSERT_FALSE(sent.empty());
  EXPECT_EQ(receiver.check("ARM_TARGET", sent.data(), sent.size()), AuthVerdict::Accepted);
  EXPECT_EQ(messageAuthOf(bus)->counters().accepted, 1);
  std::filesystem::remove(key);
}

TEST_F(ViewNodeTest, ATargetIsRepeatedWithTheSameIdUntilTheControllerNamesIt) {
  ViewNode node(settings(true), bus, clock);
  const json reply = json::parse(node.onPageMessage(R"({"type":"joint_target","q":[0.1,0.2,0.3]})", 0));
  const int64_t id = reply["id"];
  node.tick(ViewNode::kResendInterval_ns - 1);  // not yet due
  node.tick(ViewNode::kResendInterval_ns);
  node.tick(2 * ViewNode::kResendInterval_ns);
  drain();
  ASSERT_EQ(joints.size(), 3u);
  for (const auto& t : joints) EXPECT_EQ(t.utime, id);  // one target to the controller, not three
  publishControllerStatus(id, 0);
  drain();
  EXPECT_TRUE(node.sentTarget().acknowledged);
  node.tick(10 * ViewNode::kResendInterval_ns);
  drain();
  EXPECT_EQ(joints.size(), 3u);
}

TEST_F(ViewNodeTest, ARejectionIsAnAnswerToo) {
  ViewNode node(settings(true), bus, clock);
  const int64_t id = json::parse(node.onPageMessage(R"({"type":"pose_target","x":9,"y":9,"alpha":0})", 0))["id"];
  publishControllerStatus(0, id);
  drain();
  EXPECT_TRUE(node.sentTarget().acknowledged);
}

TEST_F(ViewNodeTest, WithoutAnAnswerItGivesUpAndSaysSo) {
  ViewNode node(settings(true), bus, clock);
  node.onPageMessage(R"({"type":"pose_target","x":0.2,"y":0.1,"alpha":0})", 0);
  for (int64_t t = 0; t <= ViewNode::kPatience_ns; t += kTickStep_ns) node.tick(t);
  EXPECT_TRUE(node.sentTarget().given_up);
  EXPECT_EQ(node.counters().targets_unanswered, 1);
  const json frame = json::parse(node.frame(ViewNode::kPatience_ns));
  EXPECT_EQ(frame["sent_target"]["given_up"], true);
  drain();
  const size_t sent = poses.size();
  EXPECT_EQ(sent, static_cast<size_t>(ViewNode::kPatience_ns / ViewNode::kResendInterval_ns));
  node.tick(2 * ViewNode::kPatience_ns);
  drain();
  EXPECT_EQ(poses.size(), sent);  // no more repeats
}

TEST_F(ViewNodeTest, AWatchingViewRefusesEveryTargetAndPublishesNothing) {
  ViewNode node(settings(false), bus, clock);
  const json pose = json::parse(node.onPageMessage(R"({"type":"pose_target","x":0.2,"y":0.1,"alpha":0})", 0));
  const json joint = json::parse(node.onPageMessage(R"({"type":"joint_target","q":[0,0,0]})", 0));
  for (const json& reply : {pose, joint}) {
    EXPECT_EQ(reply["ok"], false);
    EXPECT_NE(reply["message"].get<std::string>().find("--control"), std::string::npos);
  }
  node.tick(ViewNode::kResendInterval_ns * 4);
  drain();
  EXPECT_TRUE(poses.empty());
  EXPECT_TRUE(joints.empty());
  EXPECT_EQ(node.counters().requests_refused, 2);
  EXPECT_EQ(node.counters().targets_sent, 0);
}

TEST_F(ViewNodeTest, ABadRequestGetsItsReasonAndSendsNothing) {
  ViewNode node(settings(true), bus, clock);
  const json reply = json::parse(node.onPageMessage(R"({"type":"joint_target","q":[0,"x",0]})", 0));
  EXPECT_EQ(reply["ok"], false);
  EXPECT_EQ(reply["request"], "joint_target");
  EXPECT_NE(reply["message"].get<std::string>().find("q[1]"), std::string::npos);
  drain();
  EXPECT_TRUE(joints.empty());
  EXPECT_EQ(node.counters().requests_invalid, 1);
}

TEST_F(ViewNodeTest, EachNewTargetHasANewerId) {
  ViewNode node(settings(true), bus, clock);
  int64_t last = 0;
  for (int i = 0; i < 5; ++i) {
    const int64_t id = json::parse(node.onPageMessage(R"({"type":"pose_target","x":0.2,"y":0.1,"alpha":0})", 0))["id"];
    EXPECT_GT(id, last);
    last = id;
  }
  EXPECT_EQ(node.counters().targets_unanswered, 4);  // each superseded before an answer
}

TEST_F(ViewNodeTest, ARunawayPageIsHeldToTwentyTargetsASecond) {
  ViewNode node(settings(true), bus, clock);
  const std::string request = R"({"type":"pose_target","x":0.2,"y":0.1,"alpha":0})";
  int sent = 0;
  for (int i = 0; i < 50; ++i) sent += json::parse(node.onPageMessage(request, 10 * kTickStep_ns))["ok"] == true;
  EXPECT_EQ(sent, ViewNode::kMaxTargetsPerSecond);
  EXPECT_EQ(node.counters().requests_throttled, 50 - ViewNode::kMaxTargetsPerSecond);
  const json later = json::parse(node.onPageMessage(request, 10 * kTickStep_ns + 1'000'000'000));
  EXPECT_EQ(later["ok"], true);  // a second later, the budget is back
  drain();
  EXPECT_EQ(poses.size(), static_cast<size_t>(ViewNode::kMaxTargetsPerSecond + 1));
}

TEST_F(ViewNodeTest, TargetIdsComeFromTheViewsClock) {
  ViewNode node(settings(true), bus, clock);
  const int64_t id = json::parse(node.onPageMessage(R"({"type":"joint_target","q":[0,0,0]})", 0))["id"];
  EXPECT_EQ(id, clock.wallUtime());
  clock.stepWall(-10'000'000);  // the wall clock steps back: ids still rise
  EXPECT_GT(json::parse(node.onPageMessage(R"({"type":"joint_target","q":[0,0,0]})", 0))["id"].get<int64_t>(), id);
}

TEST_F(ViewNodeTest, WithAPrefixItWatchesAndSteersThatArmOnly) {
  ViewSettings left = settings(true);
  left.channel_prefix = "LEFT_";
  ViewNode node(left, bus, clock);
  std::vector<int64_t> left_targets;
  bus.subscribe("LEFT_ARM_TARGET", [&](const uint8_t* d, size_t n, int64_t) {
    arm::pose_target_t t;
    if (t.decode(d, 0, static_cast<int>(n)) == static_cast<int>(n)) left_targets.push_back(t.utime);
  }, LcmBus::Delivery::Each);
  arm::joint_state_t state{};
  state.utime = 1;
  state.num_joints = 3;
  state.position = {0.1, 0.2, 0.3};
  state.velocity.assign(3, 0.0);
  state.torque.assign(3, 0.0);
  std::vector<uint8_t> bytes(static_cast<size_t>(state.getEncodedSize()));
  state.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  bus.publish("ARM_STATE", bytes.data(), bytes.size());  // another arm's
  drain();
  EXPECT_FALSE(node.snapshot().state.seen());
  bus.publish("LEFT_ARM_STATE", bytes.data(), bytes.size());
  drain();
  EXPECT_TRUE(node.snapshot().state.seen());
  const int64_t id = json::parse(node.onPageMessage(R"({"type":"pose_target","x":0.2,"y":0.1,"alpha":0})", 0))["id"];
  drain();
  EXPECT_TRUE(poses.empty());  // nothing on the unprefixed arm's channel
  ASSERT_EQ(left_targets.size(), 1u);
  EXPECT_EQ(left_targets[0], id);
}

}  // namespace
}  // namespace arm::view
