#include "run_log.hpp"

#include <arm/controller_status_t.hpp>
#include <arm/joint_state_t.hpp>
#include <fmt/format.h>

#include <iostream>

#include "arm_lcm/message_checks.hpp"
#include "arm_lcm/message_conversions.hpp"
#include "arm_lcm/status_checks.hpp"
#include "log_reader.hpp"

namespace arm::armctl {
namespace {

// RFC 4180: a field with a comma, a quote or a line break is quoted, its quotes doubled.
std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

}  // namespace

RunLog readRunLog(const std::string& path, const Channels& channels, const ArmGeometry& geometry) {
  LcmLogReader reader(path);
  RunLog run;
  arm::joint_state_t state;
  arm::controller_status_t status;
  std::optional<StatusSample> current;
  while (const auto event = reader.next()) {
    ++run.events;
    if (event->channel == channels.state) {
      if (!decodeChecked(state, event->data, event->size) || check(state)) {
        ++run.malformed_states;
        continue;
      }
      if (!run.samples.empty() && run.samples.back().seq == state.seq) {
        ++run.repeated_states;
        continue;
      }
      RunSample& s = run.samples.emplace_back();
      s.utime = state.utime;
      s.seq = state.seq;
      s.q = toJointVector(state.position);
      s.torque = toJointVector(state.torque);
      s.tool = forwardKinematics(geometry, s.q);
      s.status = current;
    } else if (event->channel == channels.controller_status) {
      if (!decodeChecked(status, event->data, event->size) || !allFinite(status.q_ref) ||
          !allFinite(status.target_pose)) {
        ++run.malformed_statuses;
        continue;
      }
      ++run.statuses;
      StatusSample& c = current.emplace();
      c.q_ref = toJointVector(status.q_ref);
      if (status.target_type != arm::controller_status_t::TARGET_NONE) {
        c.target = Pose2d{status.target_pose[0], status.target_pose[1], status.target_pose[2]};
      }
      c.mode = status.mode;
      c.program_move = status.target_type == arm::controller_status_t::TARGET_PROGRAM ? status.program_move : 0;
      c.motion_state = status.motion_state;
    }
  }
  return run;
}

RunLog readRunLogReporting(const std::string& path, const SystemConfig& config) {
  const Channels channels = Channels::withPrefix(config.lcm.channel_prefix);
  RunLog run = readRunLog(path, channels, config.geometry);
  std::cerr << path << ": " << describe(run) << "\n";
  if (run.samples.empty()) {
    std::cerr << "armctl: no joint states on channel '" << channels.state << "' in '" << path
              << "' (not an LCM log, empty, or another --channel-prefix?)\n";
  }
  return run;
}

std::string describe(const RunLog& run) {
  std::string text = fmt::format("{} events: {} joint states, {} controller statuses", run.events,
                                 run.samples.size(), run.statuses);
  if (run.repeated_states > 0) text += fmt::format(", {} repeated states kept once", run.repeated_states);
  if (run.malformed_states + run.malformed_statuses > 0) {
    text += fmt::format("; skipped malformed: {} states, {} controller statuses", run.malformed_states,
                        run.malformed_statuses);
  }
  return text;
}

const std::vector<std::string>& csvColumns() {
  static const std::vector<std::string> columns{
      "t_s",     "utime",   "seq",     "q1",       "q2",       "q3",       "q_ref1",  "q_ref2",
      "q_ref3",  "torque1", "torque2", "torque3",  "tool_x",   "tool_y",   "tool_alpha",
      "target_x", "target_y", "target_alpha", "mode", "program_move", "motion_state"};
  return columns;
}

void writeCsv(std::ostream& out, const RunLog& run) {
  const auto& columns = csvColumns();
  for (size_t i = 0; i < columns.size(); ++i) out << (i == 0 ? "" : ",") << columns[i];
  out << "\n";
  if (run.samples.empty()) return;
  const int64_t t0 = run.samples.front().utime;
  std::string row;
  for (const RunSample& s : run.samples) {
    // Shortest round-trip form: the CSV holds exactly what was logged.
    row = fmt::format("{:.6f},{},{},{},{},{},", static_cast<double>(s.utime - t0) * 1e-6, s.utime, s.seq,
                      s.q[0], s.q[1], s.q[2]);
    if (s.status) {
      row += fmt::format("{},{},{},", s.status->q_ref[0], s.status->q_ref[1], s.status->q_ref[2]);
    } else {
      row += ",,,";
    }
    row += fmt::format("{},{},{},{},{},{},", s.torque[0], s.torque[1], s.torque[2], s.tool.x,
                       s.tool.y, s.tool.alpha);
    if (s.status && s.status->target) {
      const Pose2d& t = *s.status->target;
      row += fmt::format("{},{},{},", t.x, t.y, t.alpha);
    } else {
      row += ",,,";
    }
    if (s.status) {
      row += csvField(s.status->mode) + ",";
      row += s.status->program_move > 0 ? std::to_string(s.status->program_move) : std::string();
      row += "," + csvField(s.status->motion_state);
    } else {
      row += ",,";
    }
    out << row << "\n";
  }
}

std::vector<MoveStart> moveStarts(const RunLog& run) {
  std::vector<MoveStart> starts;
  if (run.samples.empty()) return starts;
  const int64_t t0 = run.samples.front().utime;
  int last = 0;
  for (const RunSample& s : run.samples) {
    const int move = s.status ? s.status->program_move : 0;
    if (move > 0 && move != last) starts.push_back({static_cast<double>(s.utime - t0) * 1e-6, move, s.tool});
    last = move;
  }
  return starts;
}

}  // namespace arm::armctl
