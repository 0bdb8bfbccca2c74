#include "arm_snapshot.hpp"

#include <utility>

#include "arm_lcm/message_checks.hpp"
#include "arm_lcm/status_checks.hpp"
#include "arm_math/types.hpp"

namespace arm::view {
namespace {

// Decodes into a fresh message, so that one failing half-way leaves the last good one as it was.
template <class Message, class Check>
void take(Latest<Message>& latest, int64_t& dropped, const uint8_t* data, size_t size, int64_t now_ns, Check&& fit) {
  Message fresh;
  if (!decodeChecked(fresh, data, size) || !fit(fresh)) {
    ++dropped;
    return;
  }
  latest.message = std::move(fresh);
  latest.received_ns = now_ns;
  ++latest.count;
}

bool armSized(int32_t n) { return n == kNumJoints; }

}  // namespace

void ArmSnapshot::onState(const uint8_t* data, size_t size, int64_t now_ns) {
  take(state, dropped, data, size, now_ns, [](const auto& m) { return armSized(m.num_joints) && !check(m); });
}
void ArmSnapshot::onControllerStatus(const uint8_t* data, size_t size, int64_t now_ns) {
  take(controller, dropped, data, size, now_ns, [](const auto& m) { return armSized(m.num_joints); });
}
void ArmSnapshot::onPlantStatus(const uint8_t* data, size_t size, int64_t now_ns) {
  take(plant, dropped, data, size, now_ns, [](const auto&) { return true; });
}
void ArmSnapshot::onBridgeStatus(const uint8_t* data, size_t size, int64_t now_ns) {
  take(bridge, dropped, data, size, now_ns, [](const auto&) { return true; });
}
void ArmSnapshot::onPoseTarget(const uint8_t* data, size_t size, int64_t now_ns) {
  take(pose_target, dropped, data, size, now_ns, [](const auto& m) { return !check(m); });
}
void ArmSnapshot::onJointTarget(const uint8_t* data, size_t size, int64_t now_ns) {
  take(joint_target, dropped, data, size, now_ns, [](const auto& m) { return armSized(m.num_joints) && !check(m); });
}

}  // namespace arm::view
