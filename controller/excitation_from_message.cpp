#include "excitation_from_message.hpp"

#include <cmath>
#include <cstdio>

#include "arm_lcm/excitation_conversion.hpp"
#include "excitation_player.hpp"

namespace arm {
namespace {

bool allFinite(const arm::excitation_t& m) {
  bool finite = std::isfinite(m.base_frequency_hz);
  for (int i = 0; i < kNumJoints; ++i) {
    finite = finite && std::isfinite(m.q_start[i]);
    for (int l = 0; l < arm::excitation_t::MAX_HARMONICS; ++l) {
      finite = finite && std::isfinite(m.a[i][l]) && std::isfinite(m.b[i][l]);
    }
  }
  return finite;
}

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

}  // namespace

static_assert(arm::excitation_t::MAX_HARMONICS == kMaxFourierHarmonics);

std::optional<ProgramRefusal> toFourierTrajectory(const arm::excitation_t& m, FourierTrajectory& t) {
  if (m.utime <= 0) {
    return ProgramRefusal{DropReason::OutOfRange,
                          "excitation utime " + std::to_string(m.utime) + ": it must be > 0 (the sender's clock, us)"};
  }
  if (m.name.size() > kMaxExcitationName) {
    return ProgramRefusal{DropReason::OutOfRange, "the excitation's name has " + std::to_string(m.name.size()) +
                                                      " bytes, more than " + std::to_string(kMaxExcitationName)};
  }
  if (!allFinite(m)) return ProgramRefusal{DropReason::NonFinite, "the excitation has a value not finite (NaN or Inf)"};
  if (m.harmonics < 1 || m.harmonics > kMaxFourierHarmonics) {
    return ProgramRefusal{DropReason::OutOfRange, "the excitation has " + std::to_string(m.harmonics) +
                                                      " harmonics: 1 to " + std::to_string(kMaxFourierHarmonics)};
  }
  if (m.periods < 1) {
    return ProgramRefusal{DropReason::OutOfRange,
                          "the excitation has " + std::to_string(m.periods) + " periods: at least 1"};
  }
  if (!(m.base_frequency_hz > 0.0 && m.base_frequency_hz <= kMaxExcitationBaseFrequency_hz)) {
    return ProgramRefusal{DropReason::OutOfRange, "the excitation's base frequency " + number(m.base_frequency_hz) +
                                                      " Hz must be > 0 and at most " +
                                                      number(kMaxExcitationBaseFrequency_hz)};
  }
  const double duration_s = m.periods / m.base_frequency_hz;
  if (duration_s > kMaxExcitationDuration_s) {
    return ProgramRefusal{DropReason::OutOfRange, "the excitation lasts " + number(duration_s) +
                                                      " s: at most " + number(kMaxExcitationDuration_s)};
  }
  t = fourierTrajectoryOf(m);
  return std::nullopt;
}

}  // namespace arm
