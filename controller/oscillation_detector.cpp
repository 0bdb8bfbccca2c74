#include "oscillation_detector.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace arm {

OscillationDetector::OscillationDetector(const OscillationConfig& config, double period_s)
    : config_(config), window_ticks_(0) {
  if (!(config.floor_rad_s > 0.0)) {
    throw std::invalid_argument("oscillation: expected a floor > 0 rad/s, received " + std::to_string(config.floor_rad_s));
  }
  if (config.half_cycles < 2 || config.half_cycles > kMaxHalfCycles) {
    throw std::invalid_argument("oscillation: expected 2.." + std::to_string(kMaxHalfCycles) +
                                " half cycles, received " + std::to_string(config.half_cycles));
  }
  if (!(period_s > 0.0 && config.window_s >= period_s && std::isfinite(config.window_s))) {
    throw std::invalid_argument("oscillation: expected a window of at least one period, received " +
                                std::to_string(config.window_s) + " s at a period of " + std::to_string(period_s) + " s");
  }
  window_ticks_ = std::llround(config.window_s / period_s);
  if (!(config.sustain_ratio > 0.0)) {
    throw std::invalid_argument("oscillation: expected a sustain ratio > 0, received " +
                                std::to_string(config.sustain_ratio));
  }
}

void OscillationDetector::reset() noexcept {
  tick_ = 0;
  joints_ = {};
}

int OscillationDetector::update(const JointVector& signal_rad_s) noexcept {
  ++tick_;
  int first = -1;
  for (int i = 0; i < kNumJoints; ++i) {
    if (step(joints_[static_cast<size_t>(i)], signal_rad_s[i]) && first < 0) first = i;
  }
  return first;
}

bool OscillationDetector::step(Joint& joint, double signal) noexcept {
  const int side = signal > config_.floor_rad_s ? 1 : (signal < -config_.floor_rad_s ? -1 : 0);
  if (side == 0 || side == joint.side) {
    if (joint.side != 0 && signal * joint.side > joint.peak) joint.peak = std::abs(signal);
    return false;
  }
  const bool ends_swing = joint.side != 0;  // the first pass of the floor starts a swing, it ends none
  if (ends_swing) {
    joint.ring[static_cast<size_t>(joint.head)] = {tick_, joint.peak};
    joint.head = (joint.head + 1) % config_.half_cycles;
    if (joint.count < config_.half_cycles) ++joint.count;
    joint.last_peak = joint.peak;
  }
  joint.side = side;
  joint.peak = std::abs(signal);
  return ends_swing && sustained(joint);
}

bool OscillationDetector::sustained(const Joint& joint) const noexcept {
  const int n = config_.half_cycles;
  if (joint.count < n) return false;
  // The ring holds exactly the last n half cycles; the oldest is at head.
  const HalfCycle& oldest = joint.ring[static_cast<size_t>(joint.head)];
  if (tick_ - oldest.end_tick > window_ticks_) return false;
  for (int j = 1; j < n; ++j) {
    const HalfCycle& before = joint.ring[static_cast<size_t>((joint.head + j - 1) % n)];
    const HalfCycle& after = joint.ring[static_cast<size_t>((joint.head + j) % n)];
    if (after.peak < config_.sustain_ratio * before.peak) return false;
  }
  return true;
}

}  // namespace arm
