#include "view_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <variant>

#include "arm_lcm/message_checks.hpp"
#include "arm_math/angles.hpp"

namespace arm::view {
namespace {

constexpr LcmBus::Delivery kEach = LcmBus::Delivery::Each;  // garbage on a channel never hides the good beside it

template <class Message>
std::vector<uint8_t> encode(const Message& m) {
  std::vector<uint8_t> bytes(static_cast<size_t>(m.getEncodedSize()));
  m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

}  // namespace

ViewNode::ViewNode(const ViewSettings& settings, LcmBus& bus, const ClockSource& clock)
    : settings_(settings), bus_(bus), clock_(clock), channels_(Channels::withPrefix(settings.channel_prefix)),
      greeting_(greetingJson(settings)) {
  const auto take = [this](void (ArmSnapshot::*on)(const uint8_t*, size_t, int64_t)) {
    return [this, on](const uint8_t* d, size_t n, int64_t) { (snapshot_.*on)(d, n, clock_.monotonicNs()); };
  };
  bus_.subscribe(channels_.state, take(&ArmSnapshot::onState), kEach);
  bus_.subscribe(channels_.controller_status, [this](const uint8_t* d, size_t n, int64_t) {
    snapshot_.onControllerStatus(d, n, clock_.monotonicNs());
    followAnswer();
  }, kEach);
  bus_.subscribe(channels_.plant_status, take(&ArmSnapshot::onPlantStatus), kEach);
  bus_.subscribe(channels_.bridge_status, take(&ArmSnapshot::onBridgeStatus), kEach);
  bus_.subscribe(channels_.pose_target, take(&ArmSnapshot::onPoseTarget), kEach);
  bus_.subscribe(channels_.joint_target, take(&ArmSnapshot::onJointTarget), kEach);
}

int64_t ViewNode::nextTargetId() {
  last_id_ = std::max(last_id_ + 1, clock_.wallUtime());
  return last_id_;
}

std::string ViewNode::onPageMessage(std::string_view text, int64_t now_ns) {
  ++counters_.requests;
  const PageRequest request = parsePageRequest(text);
  if (const auto* bad = std::get_if<BadRequest>(&request)) {
    ++counters_.requests_invalid;
    int64_t suppressed = 0;
    if (invalid_log_.allow(now_ns, suppressed)) {
      spdlog::warn("arm-view: a page's request was refused: {}{}", bad->error,
                   suppressed > 0 ? fmt::format(" ({} more since the last report)", suppressed) : "");
    }
    return replyJson(bad->request, false, 0, bad->error);
  }
  const bool pose = std::holds_alternative<PoseRequest>(request);
  const std::string kind = pose ? "pose_target" : "joint_target";
  if (!settings_.control) {
    ++counters_.requests_refused;
    return replyJson(kind, false, 0, "this view only watches: start arm-view with --control to send targets");
  }
  if (throttled(now_ns)) {
    ++counters_.requests_throttled;
    return replyJson(kind, false, 0,
                     "too many targets: at most " + std::to_string(kMaxTargetsPerSecond) + " a second; not sent");
  }
  const int64_t id = nextTargetId();
  std::string description;
  if (const auto* p = std::get_if<PoseRequest>(&request)) {
    arm::pose_target_t target{};
    target.utime = id;
    target.x = p->x;
    target.y = p->y;
    target.alpha = p->alpha;
    target.elbow = p->elbow;
    pending_channel_ = channels_.pose_target;
    pending_bytes_ = encode(target);
    description = fmt::format("pose x {:.4f} m, y {:.4f} m, alpha {:.2f} deg, elbow {}", p->x, p->y,
                              radToDeg(p->alpha), elbowName(p->elbow));
  } else {
    const auto& j = std::get<JointRequest>(request);
    arm::joint_target_t target{};
    target.utime = id;
    target.num_joints = kNumJoints;
    target.position.assign(j.q, j.q + kNumJoints);
    pending_channel_ = channels_.joint_target;
    pending_bytes_ = encode(target);
    description = fmt::format("joints {:.2f}, {:.2f}, {:.2f} deg", radToDeg(j.q[0]), radToDeg(j.q[1]), radToDeg(j.q[2]));
  }
  if (sent_.id != 0 && !sent_.acknowledged && !sent_.given_up) ++counters_.targets_unanswered;  // superseded
  sent_ = {id, false, false};
  pending_since_ns_ = now_ns;
  ++counters_.targets_sent;
  spdlog::info("arm-view: target {} from a page: {}", id, description);
  last_send_ns_ = now_ns;
  if (!publishPending()) {
    sent_.given_up = true;  // told "not sent", the page must not see the arm move later
    pending_bytes_.clear();
    return replyJson(kind, false, id, "LCM refused to publish the target; not sent");
  }
  return replyJson(kind, true, id, "sent " + description);
}

bool ViewNode::publishPending() {
  if (bus_.publish(pending_channel_, pending_bytes_.data(), pending_bytes_.size())) return true;
  ++counters_.publish_failures;
  return false;
}

bool ViewNode::throttled(int64_t now_ns) {
  if (now_ns - budget_window_ns_ >= 1'000'000'000) {
    budget_window_ns_ = now_ns;
    budget_used_ = 0;
  }
  return ++budget_used_ > kMaxTargetsPerSecond;
}

void ViewNode::followAnswer() {
  if (sent_.id == 0 || sent_.acknowledged) return;
  const auto& s = snapshot_.controller.message;
  if (s.target_utime == sent_.id || s.last_rejected_utime == sent_.id) sent_.acknowledged = true;
}

void ViewNode::tick(int64_t now_ns) {
  if (sent_.id == 0 || sent_.acknowledged || sent_.given_up) return;
  if (now_ns - pending_since_ns_ >= kPatience_ns) {
    sent_.given_up = true;
    ++counters_.targets_unanswered;
    spdlog::warn("arm-view: the controller did not answer target {} within {} s; is it running on {}?", sent_.id,
                 kPatience_ns / 1'000'000'000, pending_channel_);
    return;
  }
  if (now_ns - last_send_ns_ >= kResendInterval_ns) {
    publishPending();
    last_send_ns_ = now_ns;
  }
}

std::string ViewNode::frame(int64_t now_ns) {
  return frameJson(snapshot_, settings_, sent_, ++counters_.frames_made, now_ns);
}

}  // namespace arm::view
