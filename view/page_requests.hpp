#pragma once
// What a page may ask of arm-view, parsed and checked. A request that does not parse, or asks for something
// out of range, gets an error naming the field, and nothing is sent.
#include <arm/joint_target_t.hpp>
#include <arm/pose_target_t.hpp>

#include <string>
#include <string_view>
#include <variant>

namespace arm::view {

inline constexpr size_t kMaxRequestBytes = 4096;

// {"type":"pose_target","x":0.25,"y":0.15,"alpha":0,"elbow":"up"}: metres and radians; elbow is "up", "down",
// "nearest" or "default" (the controller's), and may be left out.
struct PoseRequest {
  double x = 0, y = 0, alpha = 0;
  int8_t elbow = arm::pose_target_t::ELBOW_DEFAULT;
};
// {"type":"joint_target","q":[0.1,0.2,0.3]}: radians, one per joint.
struct JointRequest {
  double q[3] = {0, 0, 0};
};
struct BadRequest {
  std::string request;  // the type, when it could be read
  std::string error;
};
using PageRequest = std::variant<PoseRequest, JointRequest, BadRequest>;

PageRequest parsePageRequest(std::string_view text);

// The word for a pose_target_t elbow code, as a page writes it: "up", "down", "nearest" or "default".
const char* elbowName(int8_t code);

}  // namespace arm::view
