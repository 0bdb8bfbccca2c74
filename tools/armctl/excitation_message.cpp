#include "excitation_message.hpp"

#include <algorithm>

namespace arm::armctl {

arm::excitation_t toExcitationMessage(const FourierTrajectory& trajectory, const std::string& name, int64_t utime) {
  arm::excitation_t m{};
  m.utime = utime;
  m.name = name;
  m.base_frequency_hz = trajectory.base_frequency_hz;
  m.harmonics = trajectory.harmonics;
  m.periods = trajectory.periods;
  const int used = std::clamp(trajectory.harmonics, 0, kMaxFourierHarmonics);
  for (int i = 0; i < kNumJoints; ++i) {
    m.q_start[i] = trajectory.q_start[i];
    for (int l = 0; l < kMaxFourierHarmonics; ++l) {
      const bool in = l < used;
      m.a[i][l] = in ? trajectory.a[static_cast<size_t>(i)][static_cast<size_t>(l)] : 0.0;
      m.b[i][l] = in ? trajectory.b[static_cast<size_t>(i)][static_cast<size_t>(l)] : 0.0;
    }
  }
  return m;  // auth: the bus signs it, or leaves it all zero
}

bool publishExcitation(LcmBus& bus, const Channels& channels, const arm::excitation_t& message) {
  return Publisher<arm::excitation_t>(bus, channels.excitation).publish(message);
}

}  // namespace arm::armctl
