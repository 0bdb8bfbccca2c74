// A libFuzzer target for one LCM type (ARM_FUZZ_MESSAGE, set by CMake): the bytes go through the same checked
// decode the processes use (decodeAndCheck + DropReporter for the control messages, the status checks for the
// status and operator messages). A message that gets through must be fit for use: 3 joints, arrays of that
// size, finite values, bounded strings, and it re-encodes to exactly the bytes it came from.
#include <arm/bridge_command_t.hpp>
#include <arm/bridge_status_t.hpp>
#include <arm/controller_status_t.hpp>
#include <arm/drive_torque_t.hpp>
#include <arm/excitation_t.hpp>
#include <arm/joint_command_t.hpp>
#include <arm/joint_state_t.hpp>
#include <arm/joint_target_t.hpp>
#include <arm/motion_command_t.hpp>
#include <arm/plant_status_t.hpp>
#include <arm/program_t.hpp>
#include <arm/pose_target_t.hpp>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "arm_lcm/drop_reporter.hpp"
#include "arm_lcm/status_checks.hpp"
#include "arm_math/types.hpp"
#include "fuzz_check.hpp"

// This file is built once per message type: the overloads for the other types stay unused there.
#pragma GCC diagnostic ignored "-Wunused-function"
namespace {

using Message = arm::ARM_FUZZ_MESSAGE;

void requireJoints(const std::vector<double>& values) {
  ARM_FUZZ_REQUIRE(values.size() == static_cast<size_t>(arm::kNumJoints));
  for (const double v : values) ARM_FUZZ_REQUIRE(std::isfinite(v));
}
void requireString(const std::string& text) {
  ARM_FUZZ_REQUIRE(text.size() <= arm::kMaxStatusString);
  ARM_FUZZ_REQUIRE(text.find('\0') == std::string::npos);
}
template <class Vector>
void requireSize(const Vector& values) {
  ARM_FUZZ_REQUIRE(values.size() == static_cast<size_t>(arm::kNumJoints));
}

// ---- the control messages: the processes' path is decodeAndCheck, a drop is counted by DropReporter ----------
arm::DropReporter g_drops;

template <class Control>
bool accept(Control& message, const uint8_t* data, size_t size) {
  if (const auto reason = arm::decodeAndCheck(message, data, size)) {
    g_drops.drop("FUZZ", *reason, 0);
    return false;
  }
  return true;
}
void requireFit(const arm::joint_state_t& m) {
  ARM_FUZZ_REQUIRE(m.num_joints == arm::kNumJoints);
  requireJoints(m.position);
  requireJoints(m.velocity);
  requireJoints(m.torque);
}
void requireFit(const arm::joint_command_t& m) {
  ARM_FUZZ_REQUIRE(m.num_joints == arm::kNumJoints);
  requireJoints(m.torque);
}
void requireFit(const arm::joint_target_t& m) {
  ARM_FUZZ_REQUIRE(m.num_joints == arm::kNumJoints);
  requireJoints(m.position);
}
void requireFit(const arm::pose_target_t& m) {
  ARM_FUZZ_REQUIRE(std::isfinite(m.x) && std::isfinite(m.y) && std::isfinite(m.alpha));
}
void requireFit(const arm::drive_torque_t& m) {
  ARM_FUZZ_REQUIRE(std::isfinite(m.torque) && std::isfinite(m.torque_target));
  ARM_FUZZ_REQUIRE(m.joint >= 0 && m.joint < arm::kNumJoints);
  ARM_FUZZ_REQUIRE(m.state_seq >= -1);
}
void requireFit(const arm::motion_command_t& m) {
  ARM_FUZZ_REQUIRE(m.utime > 0);
  ARM_FUZZ_REQUIRE(m.action >= arm::motion_command_t::STOP && m.action <= arm::motion_command_t::RECOVER);
  ARM_FUZZ_REQUIRE(m.action != arm::motion_command_t::SET_SPEED || std::isfinite(m.speed));
}

// ---- the status and operator messages: armctl and the bridge decode them with the status checks --------------
bool accept(arm::controller_status_t& m, const uint8_t* d, size_t n) { return arm::decodeChecked(m, d, n); }
bool accept(arm::plant_status_t& m, const uint8_t* d, size_t n) { return arm::decodeChecked(m, d, n); }
bool accept(arm::bridge_status_t& m, const uint8_t* d, size_t n) { return arm::decodeChecked(m, d, n); }
bool accept(arm::bridge_command_t& m, const uint8_t* d, size_t n) { return arm::decodeChecked(m, d, n); }
bool accept(arm::program_t& m, const uint8_t* d, size_t n) { return arm::decodeChecked(m, d, n); }
bool accept(arm::excitation_t& m, const uint8_t* d, size_t n) { return arm::decodeChecked(m, d, n); }

void requireFit(const arm::controller_status_t& m) {
  ARM_FUZZ_REQUIRE(m.num_joints == arm::kNumJoints);
  requireString(m.mode);
  requireString(m.message);
  requireString(m.last_rejection);
  requireString(m.motion_state);
  requireString(m.motion_reply);
  requireString(m.program_name);
  requireSize(m.target_q);
  requireSize(m.q_ref);
  requireSize(m.q);
  requireSize(m.q_error);
  requireSize(m.torque);
}
void requireFit(const arm::plant_status_t& m) {
  requireString(m.model);
  requireString(m.command_link);
  requireString(m.message);
}
void requireFit(const arm::bridge_status_t& m) {
  ARM_FUZZ_REQUIRE(m.num_axes == arm::kNumJoints);
  for (const std::string* s : {&m.state, &m.message, &m.protocol, &m.can_interface, &m.last_error_frame}) {
    requireString(*s);
  }
  requireSize(m.node_id);
  requireSize(m.axis_state);
  requireSize(m.axis_error);
  requireSize(m.axis_error_text);
  requireSize(m.feedback_age_us);
  for (const std::string& s : m.axis_state) requireString(s);
  for (const std::string& s : m.axis_error_text) requireString(s);
}
void requireFit(const arm::bridge_command_t& m) { requireString(m.action); }
void requireFit(const arm::program_t& m) {
  ARM_FUZZ_REQUIRE(m.num_moves >= 0 && m.num_moves <= arm::program_t::MAX_MOVES);
  ARM_FUZZ_REQUIRE(m.moves.size() == static_cast<size_t>(m.num_moves));
  requireString(m.name);
}
void requireFit(const arm::excitation_t& m) { requireString(m.name); }  // its values: the controller's check

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  spdlog::set_level(spdlog::level::off);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static Message warm;  // the processes decode into a message kept from one to the next
  if (!accept(warm, data, size)) return 0;
  requireFit(warm);
  const int encoded_size = warm.getEncodedSize();
  ARM_FUZZ_REQUIRE(encoded_size == static_cast<int>(size));
  std::vector<uint8_t> again(size);
  ARM_FUZZ_REQUIRE(warm.encode(again.data(), 0, encoded_size) == encoded_size);
  ARM_FUZZ_REQUIRE(std::memcmp(again.data(), data, size) == 0);
  return 0;
}
