#include "identify_recordings.hpp"

#include <arm/bridge_status_t.hpp>
#include <arm/controller_status_t.hpp>
#include <arm/drive_torque_t.hpp>
#include <arm/excitation_t.hpp>
#include <arm/joint_state_t.hpp>
#include <fmt/format.h>

#include "arm_lcm/excitation_conversion.hpp"
#include "arm_lcm/message_checks.hpp"
#include "arm_lcm/message_conversions.hpp"
#include "arm_lcm/status_checks.hpp"
#include "log_reader.hpp"

namespace arm::armctl {

IdentifyLog readIdentifyLog(const std::string& path, const Channels& channels, double report_lag_s,
                            double max_gap_s) {
  LcmLogReader reader(path);
  IdentifyLog log;
  arm::joint_state_t state;
  arm::controller_status_t status;
  arm::excitation_t excitation;
  arm::drive_torque_t report;
  arm::bridge_status_t bridge;
  TorqueReports reports;
  // The excitation the latest status says the controller plays: an index, as the vector grows while it plays.
  int playing = -1;
  int64_t last_seq = -1;
  while (const auto event = reader.next()) {
    ++log.events;
    if (event->channel == channels.excitation) {
      // Sent again until the controller took it: each copy once.
      if (!decodeChecked(excitation, event->data, event->size)) {
        ++log.malformed;
        continue;
      }
      const ExcitationRecording* same = findExcitation(log, excitation.name);
      if (same != nullptr && same->id == excitation.utime) continue;
      ExcitationRecording& e = log.excitations.emplace_back();
      e.name = excitation.name;
      e.id = excitation.utime;
      e.trajectory = fourierTrajectoryOf(excitation);
    } else if (event->channel == channels.controller_status) {
      if (!decodeChecked(status, event->data, event->size)) {
        ++log.malformed;
        continue;
      }
      int named = -1;
      for (size_t i = 0; i < log.excitations.size(); ++i) {
        if (log.excitations[i].id == status.target_utime) named = static_cast<int>(i);
      }
      if (playing >= 0 && playing != named) {
        ExcitationRecording& left = log.excitations[static_cast<size_t>(playing)];
        if (left.ended.empty() && !left.completed) {
          left.ended = status.message.empty() ? "the controller took another target" : status.message;
        }
      }
      playing = named >= 0 && status.mode == "moving" ? named : -1;
      if (named < 0) continue;
      ExcitationRecording& e = log.excitations[static_cast<size_t>(named)];
      if (status.mode == "holding") e.completed = true;
      if (!status.reflex.empty()) e.ended = fmt::format("reflex {}: {}", status.reflex, status.message);
    } else if (event->channel == channels.bridge_status) {
      if (decodeChecked(bridge, event->data, event->size)) log.bridge_protocol = bridge.protocol;
    } else if (event->channel == channels.drive_torque) {
      if (!decodeChecked(report, event->data, event->size) || check(report)) {
        ++log.malformed;
        continue;
      }
      ++log.torque_reports;
      reports[static_cast<size_t>(report.joint)].push_back({static_cast<double>(report.utime) * 1e-6, report.torque});
    } else if (event->channel == channels.state) {
      if (!decodeChecked(state, event->data, event->size) || check(state)) {
        ++log.malformed;
        continue;
      }
      if (state.seq == last_seq) {
        ++log.repeated_states;
        continue;
      }
      last_seq = state.seq;
      if (playing < 0) continue;
      Recording& ticks = log.excitations[static_cast<size_t>(playing)].ticks;
      // A bridge may stamp two states alike (their frames read in one go): the later one is the newer measurement.
      // One stamped before the last (a frame read late keeps its own time) says nothing the fit can place: skipped.
      const double t_s = static_cast<double>(state.utime) * 1e-6;
      if (!ticks.empty() && t_s < ticks.back().t_s) {
        ++log.out_of_order_states;
        continue;
      }
      if (!ticks.empty() && ticks.back().t_s == t_s) {
        ++log.same_time_states;
        ticks.pop_back();
      }
      RecordedTick& tick = ticks.emplace_back();
      tick.t_s = t_s;
      tick.position_rad = toJointVector(state.position);
      tick.velocity_rad_s = toJointVector(state.velocity);
      tick.torque_Nm = toJointVector(state.torque);
    }
  }
  for (ExcitationRecording& e : log.excitations) e.torque = useReportedTorque(e.ticks, reports, report_lag_s, max_gap_s);
  return log;
}

const ExcitationRecording* findExcitation(const IdentifyLog& log, const std::string& name) {
  const ExcitationRecording* found = nullptr;
  for (const ExcitationRecording& e : log.excitations) {
    if (e.name == name) found = &e;
  }
  return found;
}

}  // namespace arm::armctl
