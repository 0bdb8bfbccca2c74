// A libFuzzer target for what arm-view takes from outside: a page's request, and the bytes of every channel it
// reads. A request is either refused with a reason or fit to send (finite, within its bounds, a known elbow); a
// frame built from whatever got through is valid JSON.
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <string_view>

#include "frame_json.hpp"
#include "fuzz_check.hpp"
#include "page_requests.hpp"

namespace {

void checkRequest(std::string_view text) {
  const arm::view::PageRequest request = arm::view::parsePageRequest(text);
  if (const auto* bad = std::get_if<arm::view::BadRequest>(&request)) {
    ARM_FUZZ_REQUIRE(!bad->error.empty());
    const auto reply = nlohmann::json::parse(arm::view::replyJson(bad->request, false, 0, bad->error), nullptr, false);
    ARM_FUZZ_REQUIRE(!reply.is_discarded());
  } else if (const auto* pose = std::get_if<arm::view::PoseRequest>(&request)) {
    for (const double v : {pose->x, pose->y, pose->alpha}) ARM_FUZZ_REQUIRE(std::isfinite(v) && std::abs(v) <= 1e3);
    ARM_FUZZ_REQUIRE(pose->elbow >= 0 && pose->elbow <= 3);
  } else {
    for (const double v : std::get<arm::view::JointRequest>(request).q) ARM_FUZZ_REQUIRE(std::isfinite(v) && std::abs(v) <= 1e3);
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) { return 0; }

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  checkRequest(std::string_view(reinterpret_cast<const char*>(data), size));
  arm::view::ArmSnapshot snapshot;
  snapshot.onState(data, size, 1);
  snapshot.onControllerStatus(data, size, 1);
  snapshot.onPlantStatus(data, size, 1);
  snapshot.onBridgeStatus(data, size, 1);
  snapshot.onPoseTarget(data, size, 1);
  snapshot.onJointTarget(data, size, 1);
  const std::string frame = arm::view::frameJson(snapshot, arm::view::ViewSettings{}, {}, 1, 2);
  ARM_FUZZ_REQUIRE(!nlohmann::json::parse(frame, nullptr, false).is_discarded());
  return 0;
}
