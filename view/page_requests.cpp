#include "page_requests.hpp"

#include <nlohmann/json.hpp>

#include <cmath>

#include "arm_math/types.hpp"

namespace arm::view {
namespace {

using nlohmann::json;

constexpr double kMaxCoordinate_m = 1e3;  // a click is on the screen; anything beyond is a broken page
constexpr double kMaxAngle_rad = 1e3;

bool readNumber(const json& request, const char* key, double limit, double& value, std::string& error) {
  const auto field = request.find(key);
  if (field == request.end() || !field->is_number()) {
    error = std::string("'") + key + "' must be a number";
    return false;
  }
  value = field->get<double>();
  if (!std::isfinite(value) || std::abs(value) > limit) {
    error = std::string("'") + key + "' must be finite and within +-" + std::to_string(static_cast<int>(limit));
    return false;
  }
  return true;
}

PageRequest poseRequest(const json& request) {
  PoseRequest pose;
  std::string error;
  if (!readNumber(request, "x", kMaxCoordinate_m, pose.x, error) ||
      !readNumber(request, "y", kMaxCoordinate_m, pose.y, error) ||
      !readNumber(request, "alpha", kMaxAngle_rad, pose.alpha, error)) {
    return BadRequest{"pose_target", error};
  }
  const auto elbow = request.find("elbow");
  if (elbow == request.end()) return pose;
  const std::string name = elbow->is_string() ? elbow->get<std::string>() : "";
  if (name == "up") pose.elbow = arm::pose_target_t::ELBOW_UP;
  else if (name == "down") pose.elbow = arm::pose_target_t::ELBOW_DOWN;
  else if (name == "nearest") pose.elbow = arm::pose_target_t::ELBOW_NEAREST;
  else if (name != "default") return BadRequest{"pose_target", "'elbow' must be \"up\", \"down\", \"nearest\" or \"default\""};
  return pose;
}

PageRequest jointRequest(const json& request) {
  const auto q = request.find("q");
  if (q == request.end() || !q->is_array() || q->size() != static_cast<size_t>(kNumJoints)) {
    return BadRequest{"joint_target", "'q' must be an array of " + std::to_string(kNumJoints) + " angles in radians"};
  }
  JointRequest joints;
  for (int i = 0; i < kNumJoints; ++i) {
    const json& v = (*q)[static_cast<size_t>(i)];
    const double value = v.is_number() ? v.get<double>() : NAN;
    if (!std::isfinite(value) || std::abs(value) > kMaxAngle_rad) {
      return BadRequest{"joint_target", "q[" + std::to_string(i) + "] must be a finite number of radians"};
    }
    joints.q[i] = value;
  }
  return joints;
}

}  // namespace

const char* elbowName(int8_t code) {
  switch (code) {
    case arm::pose_target_t::ELBOW_UP: return "up";
    case arm::pose_target_t::ELBOW_DOWN: return "down";
    case arm::pose_target_t::ELBOW_NEAREST: return "nearest";
    default: return "default";
  }
}

PageRequest parsePageRequest(std::string_view text) {
  if (text.size() > kMaxRequestBytes) return BadRequest{"", "a request is at most 4096 bytes"};
  const json request = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (request.is_discarded() || !request.is_object()) return BadRequest{"", "a request must be a JSON object"};
  const auto type = request.find("type");
  const std::string name = type != request.end() && type->is_string() ? type->get<std::string>() : "";
  if (name == "pose_target") return poseRequest(request);
  if (name == "joint_target") return jointRequest(request);
  return BadRequest{name, "unknown request type '" + name + "': expected \"pose_target\" or \"joint_target\""};
}

}  // namespace arm::view
