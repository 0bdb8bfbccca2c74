#include "identify_recordings.hpp"

#include <arm/controller_status_t.hpp>
#include <arm/excitation_t.hpp>
#include <arm/joint_state_t.hpp>
#include <fmt/format.h>

#include "arm_lcm/message_checks.hpp"
#include "arm_lcm/message_conversions.hpp"
#include "arm_lcm/status_checks.hpp"
#include "excitation_message.hpp"
#include "log_reader.hpp"

namespace arm::armctl {

IdentifyLog readIdentifyLog(const std::string& path, const Channels& channels) {
  LcmLogReader reader(path);
  IdentifyLog log;
  arm::joint_state_t state;
  arm::controller_status_t status;
  arm::excitation_t excitation;
  ExcitationRecording* playing = nullptr;  // the excitation the latest status says the controller plays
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
      e.trajectory = fromExcitationMessage(excitation);
    } else if (event->channel == channels.controller_status) {
      if (!decodeChecked(status, event->data, event->size)) {
        ++log.malformed;
        continue;
      }
      ExcitationRecording* named = nullptr;
      for (ExcitationRecording& e : log.excitations) {
        if (e.id == status.target_utime) named = &e;
      }
      if (playing != nullptr && playing != named && playing->ended.empty() && !playing->completed) {
        playing->ended = status.message.empty() ? "the controller took another target" : status.message;
      }
      playing = named != nullptr && status.mode == "moving" ? named : nullptr;
      if (named != nullptr && status.mode == "holding") named->completed = true;
      if (named != nullptr && !status.reflex.empty()) named->ended = fmt::format("reflex {}: {}", status.reflex, status.message);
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
      if (playing == nullptr) continue;
      RecordedTick& tick = playing->ticks.emplace_back();
      tick.t_s = static_cast<double>(state.utime) * 1e-6;
      tick.position_rad = toJointVector(state.position);
      tick.velocity_rad_s = toJointVector(state.velocity);
      tick.torque_Nm = toJointVector(state.torque);
    }
  }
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
