#include "frame_json.hpp"

#include <nlohmann/json.hpp>

#include <cmath>

#include "arm_lcm/channels.hpp"
#include "arm_math/path_piece.hpp"
#include "page_requests.hpp"

namespace arm::view {
namespace {

using nlohmann::json;

constexpr int kJointPathSamples = 32;  // a line in joint space is a curve for the tool
constexpr int kCurvePathSamples = 24;

// Invalid UTF-8 in a hostile status string becomes U+FFFD instead of an exception.
std::string dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

template <class Values>
json array(const Values& values) {
  json a = json::array();
  for (const double v : values) a.push_back(v);  // NaN and Inf become null
  return a;
}

JointVector joints(const std::vector<double>& values) {
  JointVector q = JointVector::Zero();
  for (int i = 0; i < kNumJoints && i < static_cast<int>(values.size()); ++i) q[i] = values[static_cast<size_t>(i)];
  return q;
}

json xy(const Eigen::Vector2d& p) { return json::array({p.x(), p.y()}); }

// Base, elbow, wrist and tool, in metres.
json points(const ArmGeometry& geometry, const JointVector& q) {
  const ArmPoints p = armPoints(geometry, q);
  return json::array({xy(p.base), xy(p.elbow), xy(p.wrist), xy(p.tool)});
}

json pose(const Pose2d& p) { return json::array({p.x, p.y, p.alpha}); }

const char* targetTypeName(int8_t type) {
  switch (type) {
    case arm::controller_status_t::TARGET_POSE: return "pose";
    case arm::controller_status_t::TARGET_JOINT: return "joint";
    case arm::controller_status_t::TARGET_PROGRAM: return "program";
    case arm::controller_status_t::TARGET_EXCITATION: return "excitation";
    default: return "none";
  }
}

// The tool's path along the active line: two points for a line in (x, y, alpha), a sampled curve for a line
// in joint space, or for a program's arc or blend.
json toolPath(const arm::controller_status_t& s, const ArmGeometry& geometry) {
  json path = json::array();
  const Eigen::Vector3d start(s.path_start[0], s.path_start[1], s.path_start[2]);
  const Eigen::Vector3d goal(s.path_goal[0], s.path_goal[1], s.path_goal[2]);
  if (s.path_space == arm::controller_status_t::PATH_POSE) {
    // A program's arc, or a blend, is drawn as the circle through its ends and its middle.
    const auto arc = s.path_curved ? PathPiece::arc(start, Eigen::Vector2d(s.path_mid[0], s.path_mid[1]), goal)
                                   : std::nullopt;
    if (arc) {
      for (int k = 0; k <= kCurvePathSamples; ++k) {
        const Eigen::Vector3d p = arc->point(arc->length() * k / kCurvePathSamples);
        path.push_back(json::array({p.x(), p.y()}));
      }
      return path;
    }
    path.push_back(json::array({start.x(), start.y()}));
    path.push_back(json::array({goal.x(), goal.y()}));
  } else if (s.path_space == arm::controller_status_t::PATH_JOINT) {
    for (int k = 0; k <= kJointPathSamples; ++k) {
      const JointVector q = start + (goal - start) * (static_cast<double>(k) / kJointPathSamples);
      const Pose2d p = forwardKinematics(geometry, q);
      path.push_back(json::array({p.x, p.y}));
    }
  }
  return path;
}

json stateJson(const Latest<arm::joint_state_t>& latest, const ArmGeometry& geometry, int64_t now_ns) {
  const auto& m = latest.message;
  const JointVector q = joints(m.position);
  return {{"age_s", latest.ageAt(now_ns)},
          {"utime", m.utime},
          {"seq", m.seq},
          {"followed", m.command_seq >= 0},
          {"reflex_hold", m.reflex_hold != 0},
          {"q", array(m.position)},
          {"w", array(m.velocity)},
          {"tau", array(m.torque)},
          {"points", points(geometry, q)},
          {"tool", pose(forwardKinematics(geometry, q))}};
}

json controllerJson(const Latest<arm::controller_status_t>& latest, const ArmGeometry& geometry, int64_t now_ns) {
  const auto& s = latest.message;
  const JointVector q_ref = joints(s.q_ref);
  return {{"age_s", latest.ageAt(now_ns)},
          {"mode", s.mode},
          {"message", s.message},
          {"target_type", targetTypeName(s.target_type)},
          {"target_utime", s.target_utime},
          {"target_pose", array(s.target_pose)},
          {"target_elbow", elbowName(s.target_elbow)},
          {"target_q", array(s.target_q)},
          {"q_ref", array(s.q_ref)},
          {"torque", array(s.torque)},
          {"reference_points", points(geometry, q_ref)},
          {"reference_pose", pose(forwardKinematics(geometry, q_ref))},
          {"path", toolPath(s, geometry)},
          {"progress", s.trajectory_progress},
          {"motion_state", s.motion_state},
          {"program_name", s.program_name},
          {"program_move", s.program_move},
          {"program_moves", s.program_moves},
          {"speed_override", s.speed_override},
          {"speed_rate", s.speed_rate},
          {"position_error_m", s.position_error_m},
          {"last_rejected_utime", s.last_rejected_utime},
          {"last_rejection", s.last_rejection},
          {"reflex", s.reflex.empty() ? json(nullptr)
                                      : json{{"name", s.reflex},
                                             {"joint", s.reflex_joint},
                                             {"value", s.reflex_value},
                                             {"threshold", s.reflex_threshold},
                                             {"reaction", s.reflex_reaction},
                                             {"unit", s.reflex_unit},
                                             {"utime", s.reflex_utime}}},
          {"contact", s.contact != 0},
          {"external_torque", array(s.external_torque)}};
}

json plantJson(const Latest<arm::plant_status_t>& latest, int64_t now_ns) {
  const auto& s = latest.message;
  return {{"age_s", latest.ageAt(now_ns)}, {"model", s.model},           {"lockstep", s.lockstep},
          {"command_link", s.command_link}, {"message", s.message},      {"sim_time_s", s.sim_time_s},
          {"ticks", s.ticks},               {"overruns", s.overruns},    {"command_timeouts", s.command_timeouts}};
}

json bridgeJson(const Latest<arm::bridge_status_t>& latest, int64_t now_ns) {
  const auto& s = latest.message;
  json axes = json::array();
  for (int i = 0; i < s.num_axes; ++i) {
    const auto k = static_cast<size_t>(i);
    axes.push_back({{"node_id", s.node_id[k]},
                    {"state", s.axis_state[k]},
                    {"error", s.axis_error[k]},
                    {"error_text", s.axis_error_text[k]},
                    {"feedback_age_us", s.feedback_age_us[k]}});
  }
  return {{"age_s", latest.ageAt(now_ns)}, {"state", s.state},     {"message", s.message},
          {"protocol", s.protocol},        {"can_interface", s.can_interface},
          {"bus_load", s.bus_load},        {"error_frames", s.error_frames},
          {"last_error_frame", s.last_error_frame}, {"axes", axes}};
}

// The newest target anyone sent, on either channel.
json lastTargetJson(const ArmSnapshot& snapshot) {
  const bool pose_newer = snapshot.pose_target.received_ns >= snapshot.joint_target.received_ns;
  if (snapshot.pose_target.seen() && pose_newer) {
    const auto& t = snapshot.pose_target.message;
    return {{"kind", "pose"}, {"utime", t.utime}, {"x", t.x}, {"y", t.y}, {"alpha", t.alpha}, {"elbow", elbowName(t.elbow)}};
  }
  if (snapshot.joint_target.seen()) {
    const auto& t = snapshot.joint_target.message;
    return {{"kind", "joint"}, {"utime", t.utime}, {"q", array(t.position)}};
  }
  return nullptr;
}

}  // namespace

std::string greetingJson(const ViewSettings& settings) {
  const ArmGeometry& g = settings.geometry;
  const double wrist_reach = g.link_lengths_m[0] + g.link_lengths_m[1];
  const Channels channels = Channels::withPrefix(settings.channel_prefix);
  return dump({{"type", "hello"},
               {"link_lengths_m", array(g.link_lengths_m)},
               {"tcp_offset_m", g.tcp_offset_m},
               {"wrist_reach_m", wrist_reach},
               {"inner_reach_m", std::abs(g.link_lengths_m[0] - g.link_lengths_m[1])},
               {"tool_reach_m", wrist_reach + std::abs(g.tcp_offset_m)},
               {"joint_min_rad", array(settings.limits.min_rad)},
               {"joint_max_rad", array(settings.limits.max_rad)},
               {"channel_prefix", settings.channel_prefix},
               {"channels", {{"state", channels.state}, {"pose_target", channels.pose_target},
                             {"joint_target", channels.joint_target}}},
               {"control", settings.control},
               {"fps", settings.fps},
               {"stale_after_s", settings.stale_after_s},
               {"trail_s", settings.trail_s},
               {"chart_s", settings.chart_s}});
}

std::string frameJson(const ArmSnapshot& snapshot, const ViewSettings& settings, const SentTarget& sent,
                      int64_t frame_seq, int64_t now_ns) {
  const ArmGeometry& g = settings.geometry;
  json frame = {{"type", "frame"}, {"seq", frame_seq}};
  frame["state"] = snapshot.state.seen() ? stateJson(snapshot.state, g, now_ns) : json(nullptr);
  frame["controller"] = snapshot.controller.seen() ? controllerJson(snapshot.controller, g, now_ns) : json(nullptr);
  frame["plant"] = snapshot.plant.seen() ? plantJson(snapshot.plant, now_ns) : json(nullptr);
  frame["bridge"] = snapshot.bridge.seen() ? bridgeJson(snapshot.bridge, now_ns) : json(nullptr);
  frame["last_target"] = lastTargetJson(snapshot);
  frame["sent_target"] = sent.id == 0 ? json(nullptr)
                                      : json{{"id", sent.id}, {"acknowledged", sent.acknowledged},
                                             {"given_up", sent.given_up}};
  frame["dropped_messages"] = snapshot.dropped;
  return dump(frame);
}

std::string replyJson(const std::string& request, bool ok, int64_t id, const std::string& message) {
  return dump({{"type", "reply"}, {"request", request}, {"ok", ok}, {"id", id}, {"message", message}});
}

}  // namespace arm::view
