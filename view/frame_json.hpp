#pragma once
// The JSON arm-view sends its pages (docs/arm-view.md has the schema). The greeting, once per page, says what
// does not change: the arm's geometry and limits, the channels, whether the page may send targets. A frame,
// at the display's pace, says what the arm is doing now. The joint and tool positions come from the arm's own
// kinematics (arm_math), so that the page draws exactly what the controller computes.
#include <cstdint>
#include <string>

#include "arm_math/joint_limits.hpp"
#include "arm_math/kinematics.hpp"
#include "arm_snapshot.hpp"

namespace arm::view {

struct ViewSettings {
  ArmGeometry geometry;
  JointLimits limits;
  std::string channel_prefix;
  bool control = false;       // whether the page may send targets (--control)
  double fps = 30.0;
  double stale_after_s = 0.5;  // a state older than this is not shown as live
  double trail_s = 5.0;        // the tool's trail
  double chart_s = 10.0;       // the strip charts
};

// The target the view itself sent last, repeated until the controller answers it.
struct SentTarget {
  int64_t id = 0;  // its utime; 0 if none
  bool acknowledged = false;  // the controller's status named it, as active or as rejected
  bool given_up = false;      // no answer within the view's patience
};

std::string greetingJson(const ViewSettings& settings);
std::string frameJson(const ArmSnapshot& snapshot, const ViewSettings& settings, const SentTarget& sent,
                      int64_t frame_seq, int64_t now_ns);

// A reply to one request of a page: {"type":"reply","request":...,"ok":...,"id":...,"message":...}.
std::string replyJson(const std::string& request, bool ok, int64_t id, const std::string& message);

}  // namespace arm::view
