// arm-view as a user runs it: the real arm-plant (lockstep), arm-controller and arm-view over real LCM, and a
// WebSocket client in the place of the browser. The page itself, in a real browser, is tests/browser.
#include <arm/joint_target_t.hpp>
#include <arm/pose_target_t.hpp>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <regex>
#include <vector>

#include "arm_system.hpp"
#include "file_wait.hpp"
#include "module_imports.hpp"
#include "websocket_client.hpp"

namespace arm::test {
namespace {

using nlohmann::json;
using std::chrono::milliseconds;
using std::chrono::seconds;

// The plant in lockstep with the controller, and the view beside them.
class ViewSystem {
 public:
  ViewSystem(const std::string& name, int port, bool control) : arm_(name, port), bus_(arm_.url()) {
    arm_.startPlant(/*lockstep=*/true);
    arm_.startController();
    std::vector<std::string> argv{ARM_VIEW_BIN, "--lcm-url", arm_.url(), "--config", arm_.config(),
                                  "--listen", "127.0.0.1:0"};
    if (control) argv.emplace_back("--control");
    log_ = arm_.dir() + "/view.log";
    view_ = std::make_unique<ChildProcess>(argv, log_);
    if (!waitForLogText(*view_, log_, "serving http://127.0.0.1:")) throw std::runtime_error(view_->describe());
    std::smatch match;
    const std::string text = view_->log();
    if (!std::regex_search(text, match, std::regex(R"(serving http://127\.0\.0\.1:(\d+)/)"))) {
      throw std::runtime_error("no URL in the view's log: " + text);
    }
    port_ = static_cast<uint16_t>(std::stoi(match[1]));
    bus_.subscribe(arm_.channels().pose_target, [this](const uint8_t* d, size_t n, int64_t) {
      arm::pose_target_t t;
      if (t.decode(d, 0, static_cast<int>(n)) == static_cast<int>(n)) poses_.push_back(t);
    }, LcmBus::Delivery::Each);
    bus_.subscribe(arm_.channels().joint_target, [this](const uint8_t*, size_t, int64_t) { ++joint_targets_; },
                   LcmBus::Delivery::Each);
  }

  uint16_t port() const { return port_; }
  ArmSystem& arm() { return arm_; }
  ChildProcess& view() { return *view_; }
  const std::vector<arm::pose_target_t>& poses() const { return poses_; }
  int jointTargets() const { return joint_targets_; }
  // Listens to the targets on LCM for a while: to see that nothing comes.
  void listen(milliseconds duration) {
    const auto end = std::chrono::steady_clock::now() + duration;
    while (std::chrono::steady_clock::now() < end) bus_.handleWithin(20);
  }
  // Listens until `done`; false if it did not happen in a minute.
  bool listenUntil(const std::function<bool()>& done) {
    const auto end = std::chrono::steady_clock::now() + seconds(60);
    while (!done() && std::chrono::steady_clock::now() < end) bus_.handleWithin(20);
    return done();
  }
  json status() { return json::parse(httpGet(port_, "/status.json").body); }
  std::string diagnostics() { return arm_.diagnostics() + "\n--- view ---\n" + view_->log(); }

 private:
  ArmSystem arm_;
  LcmBus bus_;
  std::unique_ptr<ChildProcess> view_;
  std::string log_;
  uint16_t port_ = 0;
  std::vector<arm::pose_target_t> poses_;
  int joint_targets_ = 0;
};

// The next message of this type that satisfies `wanted`; null when none came in time.
json receiveUntil(WebSocketClient& page, const std::string& type, const std::function<bool(const json&)>& wanted,
                  milliseconds timeout = seconds(60)) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    const auto text = page.receive(seconds(10));
    if (!text) return nullptr;
    json message = json::parse(*text);
    if (message["type"] == type && wanted(message)) return message;
  }
  return nullptr;
}
json receiveType(WebSocketClient& page, const std::string& type) {
  return receiveUntil(page, type, [](const json&) { return true; });
}

TEST(ArmView, AViewWithoutControlWatchesAndRefusesTargetsFromThePage) {
  ViewSystem system("view_watch_only", 7901, /*control=*/false);
  WebSocketClient page(system.port());
  const json hello = receiveType(page, "hello");
  ASSERT_FALSE(hello.is_null()) << system.diagnostics();
  EXPECT_EQ(hello["control"], false);
  EXPECT_DOUBLE_EQ(hello["wrist_reach_m"].get<double>(), 0.4);
  // Live data: a frame with a state the plant published a moment ago.
  const json live = receiveUntil(page, "frame", [](const json& f) { return !f["state"].is_null(); });
  ASSERT_FALSE(live.is_null()) << system.diagnostics();
  EXPECT_LT(live["state"]["age_s"].get<double>(), 5.0);

  page.send(R"({"type":"pose_target","x":0.25,"y":0.15,"alpha":0,"elbow":"up"})");
  const json pose_reply = receiveType(page, "reply");
  ASSERT_FALSE(pose_reply.is_null());
  EXPECT_EQ(pose_reply["ok"], false);
  EXPECT_NE(pose_reply["message"].get<std::string>().find("--control"), std::string::npos) << pose_reply;
  page.send(R"({"type":"joint_target","q":[0.5,0.5,0.5]})");
  EXPECT_EQ(receiveType(page, "reply")["ok"], false);

  system.listen(milliseconds(1500));  // the view's resend interval is 250 ms: a repeat would be seen
  EXPECT_TRUE(system.poses().empty());
  EXPECT_EQ(system.jointTargets(), 0);
  const json status = system.status();
  EXPECT_EQ(status["requests_refused"], 2);
  EXPECT_EQ(status["targets_sent"], 0);
  ASSERT_TRUE(system.arm().waitFor([&] { return system.arm().listener().hasStatus(); }));
  EXPECT_EQ(system.arm().listener().status().targets_accepted, 0);
  EXPECT_TRUE(system.view().running());
}

TEST(ArmView, AClickFromAControllingPageMovesTheArmThereAndEveryPageSeesIt) {
  ViewSystem system("view_control", 7902, /*control=*/true);
  WebSocketClient page(system.port());
  WebSocketClient watcher(system.port());  // a second browser at the same time
  ASSERT_EQ(receiveType(page, "hello")["control"], true) << system.diagnostics();
  ASSERT_FALSE(receiveUntil(page, "frame", [](const json& f) { return !f["state"].is_null(); }).is_null());

  page.send(R"({"type":"pose_target","x":0.25,"y":0.15,"alpha":0.2,"elbow":"up"})");
  const json reply = receiveType(page, "reply");
  ASSERT_EQ(reply["ok"], true) << reply;
  const int64_t id = reply["id"];

  // On LCM: the target itself, with its id.
  ASSERT_TRUE(system.listenUntil([&] { return !system.poses().empty(); })) << system.diagnostics();
  EXPECT_EQ(system.poses().front().utime, id);
  EXPECT_DOUBLE_EQ(system.poses().front().x, 0.25);
  EXPECT_DOUBLE_EQ(system.poses().front().y, 0.15);
  EXPECT_DOUBLE_EQ(system.poses().front().alpha, 0.2);
  EXPECT_EQ(system.poses().front().elbow, arm::pose_target_t::ELBOW_UP);

  // The arm reaches it, and both pages draw it there.
  for (WebSocketClient* client : {&page, &watcher}) {
    const json held = receiveUntil(*client, "frame", [id](const json& f) {
      return !f["controller"].is_null() && f["controller"]["target_utime"] == id && f["controller"]["mode"] == "holding";
    });
    ASSERT_FALSE(held.is_null()) << system.diagnostics();
    const json tool = held["state"]["tool"];
    EXPECT_NEAR(tool[0].get<double>(), 0.25, 1e-3);
    EXPECT_NEAR(tool[1].get<double>(), 0.15, 1e-3);
    EXPECT_NEAR(tool[2].get<double>(), 0.2, 1e-2);
    const json path = held["controller"]["path"];
    ASSERT_EQ(path.size(), 2u);  // the straight line it followed, from the stretched arm to the target
    EXPECT_NEAR(path[0][0].get<double>(), 0.4, 1e-3);  // the arm sagged a little while the brakes took over
    EXPECT_NEAR(path[0][1].get<double>(), 0.0, 1e-3);
    EXPECT_DOUBLE_EQ(path[1][0].get<double>(), 0.25);
    EXPECT_EQ(held["last_target"]["utime"], id);
    EXPECT_EQ(held["sent_target"]["acknowledged"], true);
  }
  EXPECT_EQ(system.status()["pages_open"], 2);
}

TEST(ArmView, ABrowserThatDoesNotReadLosesFramesAndSlowsNothingElse) {
  ViewSystem system("view_slow_page", 7907, /*control=*/false);
  WebSocketClient stuck(system.port(), "", 4096);  // connects, then never reads
  WebSocketClient live(system.port());
  ASSERT_FALSE(receiveType(live, "hello").is_null()) << system.diagnostics();
  // The stuck page's socket fills; from then on each new frame replaces the one waiting for it.
  int64_t dropped = 0;
  int64_t frames_seen = 0;
  const auto end = std::chrono::steady_clock::now() + seconds(120);
  while (dropped < 30 && std::chrono::steady_clock::now() < end) {
    const json frame = receiveType(live, "frame");  // the live page keeps up all the while
    ASSERT_FALSE(frame.is_null()) << system.diagnostics();
    ++frames_seen;
    if (frames_seen % 30 == 0) dropped = system.status()["frames_dropped"];
  }
  EXPECT_GE(dropped, 30) << "the stuck page never fell behind";
  const json fresh = receiveUntil(live, "frame", [](const json& f) { return !f["state"].is_null(); });
  ASSERT_FALSE(fresh.is_null());
  EXPECT_LT(fresh["state"]["age_s"].get<double>(), 5.0);  // LCM's side went on: the state is new
  const json status = system.status();
  EXPECT_EQ(status["pages_open"], 2);  // the stuck page is held, not dropped, and costs one frame
  EXPECT_TRUE(system.view().running());
}

TEST(ArmView, AnUnreachableClickGetsTheControllersReason) {
  ViewSystem system("view_unreachable", 7903, /*control=*/true);
  WebSocketClient page(system.port());
  ASSERT_FALSE(receiveType(page, "hello").is_null()) << system.diagnostics();
  ASSERT_FALSE(receiveUntil(page, "frame", [](const json& f) { return !f["controller"].is_null(); }).is_null());
  page.send(R"({"type":"pose_target","x":0.45,"y":0.0,"alpha":0})");
  const int64_t id = receiveType(page, "reply")["id"];
  const json rejected = receiveUntil(page, "frame", [id](const json& f) {
    return !f["controller"].is_null() && f["controller"]["last_rejected_utime"] == id;
  });
  ASSERT_FALSE(rejected.is_null()) << system.diagnostics();
  EXPECT_NE(rejected["controller"]["last_rejection"].get<std::string>().find("out of reach"), std::string::npos)
      << rejected["controller"]["last_rejection"];
}

TEST(ArmView, BadRequestsGetTheirReasonAndTheViewGoesOn) {
  ViewSystem system("view_bad_requests", 7904, /*control=*/true);
  {
    WebSocketClient page(system.port());
    ASSERT_FALSE(receiveType(page, "hello").is_null()) << system.diagnostics();
    page.send("not json at all");
    const json reply = receiveType(page, "reply");
    EXPECT_EQ(reply["ok"], false);
    EXPECT_NE(reply["message"].get<std::string>().find("JSON object"), std::string::npos);
    page.send(R"({"type":"pose_target","x":NaN,"y":0,"alpha":0})");
    EXPECT_EQ(receiveType(page, "reply")["ok"], false);
    page.send(R"({"type":"pose_target","x":0.2,"y":0.1,"alpha":1e308})");
    EXPECT_NE(receiveType(page, "reply")["message"].get<std::string>().find("'alpha'"), std::string::npos);
    // Past the size limit the view closes that page's socket, and only that one, saying why.
    // The view may close it while the message is still being written: the write then fails (a reset).
    const bool written = page.send(std::string(64 * 1024, 'x'));
    EXPECT_TRUE(receiveUntil(page, "reply", [](const json&) { return true; }, seconds(30)).is_null());
    EXPECT_TRUE(!written || page.closedByServer());
    if (page.closeCode() != 0) {
      EXPECT_EQ(page.closeCode(), 1009);  // message too big
    }
  }
  WebSocketClient again(system.port());
  ASSERT_FALSE(receiveType(again, "hello").is_null()) << system.diagnostics();
  EXPECT_TRUE(system.view().running());
  system.listen(milliseconds(300));
  EXPECT_TRUE(system.poses().empty());  // nothing bad reached LCM
  EXPECT_EQ(system.status()["requests_invalid"], 3);
}

TEST(ArmView, ServesThePageAndRefusesOtherSites) {
  ViewSystem system("view_http", 7905, /*control=*/true);
  const HttpReply page = httpGet(system.port(), "/");
  EXPECT_EQ(page.status, 200);
  EXPECT_NE(page.body.find("<canvas id=\"workspace\""), std::string::npos);
  EXPECT_NE(page.body.find(R"(<script type="module" src="main.js">)"), std::string::npos);
  // Each module the script imports, fetched as the browser does: JavaScript, or the browser would not run it.
  const std::set<std::string> modules = modulesFromMain([&system](const std::string& path) {
    const HttpReply module = httpGet(system.port(), path);
    EXPECT_EQ(module.status, 200) << path;
    EXPECT_EQ(module.content_type, "text/javascript; charset=utf-8") << path;
    return module.body;
  });
  EXPECT_GE(modules.size(), 6U) << "main, socket, panel, canvas, charts and input at least";
  const HttpReply styles = httpGet(system.port(), "/view.css");
  EXPECT_EQ(styles.status, 200);
  EXPECT_EQ(styles.content_type, "text/css; charset=utf-8");
  EXPECT_EQ(httpGet(system.port(), "/no-such-file").status, 404);
  EXPECT_EQ(httpGet(system.port(), "/no-such-module.js").status, 404);
  EXPECT_EQ(httpGet(system.port(), "/view.js").status, 404);  // the one script before the modules
  // A page of another site must not steer the arm through the visitor's browser.
  try {
    WebSocketClient foreign(system.port(), "http://evil.example");
    ADD_FAILURE() << "a page of another site got a WebSocket";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("declined"), std::string::npos) << e.what();
  }
  EXPECT_EQ(httpGet(system.port(), "/ws", "http://evil.example").status, 403);  // what the refusal answers
  EXPECT_EQ(httpGet(system.port(), "/", "", "evil.example:8080").status, 403);  // DNS rebinding
  WebSocketClient own(system.port(), "http://127.0.0.1:" + std::to_string(system.port()));
  EXPECT_FALSE(receiveType(own, "hello").is_null());
  EXPECT_EQ(system.status()["requests_forbidden"], 3);
}

}  // namespace
}  // namespace arm::test
