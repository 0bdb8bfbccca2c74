// Google Benchmark micro-benchmarks of the functions every tick runs: IK, one controller tick (on a line and in a
// program), one plant step, the ODrive codec, and the LCM encode and decode of the loop's two messages (into a kept
// message, as the nodes do); the MAC of a signed message; and the planning of a program, which runs once when one is
// taken in.
#include <arm/joint_command_t.hpp>
#include <arm/joint_state_t.hpp>
#include <benchmark/benchmark.h>

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "arm_can/odrive_cansimple.hpp"
#include "arm_config/config.hpp"
#include "arm_lcm/message_checks.hpp"
#include "arm_lcm/message_conversions.hpp"
#include "arm_math/kinematics.hpp"
#include "arm_math/seed_model.hpp"
#include "arm_signing/message_auth.hpp"
#include "motion_controller.hpp"

namespace {

const arm::SystemConfig& config() {
  static const arm::SystemConfig c = arm::parseConfig("", "defaults");
  return c;
}

// The physical arm: the rigid-body model and the computed-torque law (config/physical-arm.toml's choices).
const arm::SystemConfig& physicalConfig() {
  static const arm::SystemConfig c = arm::parseConfig("", "physical",
                                                      {"dynamics.model = \"rigid_body\"",
                                                       "controller.law = \"computed_torque\""});
  return c;
}

void BM_InverseKinematics(benchmark::State& state) {
  arm::Pose2d pose{0.3, 0.1, 0.5236};
  for (auto _ : state) {
    benchmark::DoNotOptimize(pose);
    const arm::IkResult ik = arm::inverseKinematics(config().geometry, pose);
    benchmark::DoNotOptimize(ik);
  }
}
BENCHMARK(BM_InverseKinematics);

void BM_ForwardKinematics(benchmark::State& state) {
  arm::JointVector q(0.98, -1.32, 0.86);
  for (auto _ : state) {
    benchmark::DoNotOptimize(q);
    benchmark::DoNotOptimize(arm::forwardKinematics(config().geometry, q));
  }
}
BENCHMARK(BM_ForwardKinematics);

// One controller tick while moving along a pose line: trajectory sample, IK, position loop and velocity PI.
void controllerTickMoving(benchmark::State& state, const arm::SystemConfig& config) {
  arm::MotionController controller(arm::motionControllerConfig(config));
  arm::JointVector q = arm::JointVector::Zero();
  const arm::JointVector w = arm::JointVector::Zero();
  const arm::JointVector applied = arm::JointVector::Zero();
  double t = 0.0;
  controller.update(q, w, applied, /*followed=*/true, t);
  controller.setPoseTarget({0.3, 0.1, 0.5236}, arm::ElbowChoice::Default, 1);
  for (auto _ : state) {
    t += 1e-6;  // a tiny step keeps the trajectory moving for every iteration
    benchmark::DoNotOptimize(controller.update(q, w, applied, /*followed=*/true, t));
  }
  if (controller.mode() != arm::ControllerMode::Moving) state.SkipWithError("the controller stopped moving");
}
void BM_ControllerTickMoving(benchmark::State& state) { controllerTickMoving(state, config()); }
BENCHMARK(BM_ControllerTickMoving);
// Computed torque: three IK solutions a tick (the reference and its rates), M(q), c, g and friction.
void BM_ControllerTickMovingComputedTorque(benchmark::State& state) { controllerTickMoving(state, physicalConfig()); }
BENCHMARK(BM_ControllerTickMovingComputedTorque);

// Five moves with blended corners, as a program: each move's line walked against reach, limits and singularities,
// the corners rounded, the path timed and its blends walked. It runs once, when a program is taken in.
std::vector<arm::ProgramMove> fiveBlendedMoves() {
  std::vector<arm::ProgramMove> moves;
  for (const auto& t : {arm::Pose2d{0.30, 0.10, 0.52}, arm::Pose2d{0.22, 0.20, 1.05}, arm::Pose2d{0.10, 0.28, 1.57},
                        arm::Pose2d{0.18, 0.12, 0.79}, arm::Pose2d{0.30, 0.05, 0.0}}) {
    arm::ProgramMove m;
    m.target = t.asVector();
    m.blend_radius = 0.02;
    moves.push_back(m);
  }
  return moves;
}

void BM_PlanFiveMoveProgram(benchmark::State& state) {
  const arm::MotionControllerConfig c = arm::motionControllerConfig(config());
  const std::vector<arm::ProgramMove> moves = fiveBlendedMoves();
  auto plan = std::make_unique<arm::ProgramPlan>();
  std::string reason;
  for (auto _ : state) {
    if (!arm::planProgram(c, moves.data(), static_cast<int>(moves.size()), arm::JointVector::Zero(), *plan, reason)) {
      state.SkipWithError(reason.c_str());
    }
    benchmark::DoNotOptimize(plan->path.duration_s());
  }
}
BENCHMARK(BM_PlanFiveMoveProgram)->Unit(benchmark::kMicrosecond);

// One controller tick inside that program's blends: the path's piece found by time, the Bezier's arc length
// inverted, IK, and the cascade; against BM_ControllerTickMoving (a single line) in the same run.
void BM_ControllerTickInAProgram(benchmark::State& state) {
  auto controller = std::make_unique<arm::MotionController>(arm::motionControllerConfig(config()));
  const std::vector<arm::ProgramMove> moves = fiveBlendedMoves();
  const arm::JointVector zero = arm::JointVector::Zero();
  double t = 0.0;
  controller->update(zero, zero, zero, /*followed=*/true, t);
  controller->setProgram(moves.data(), static_cast<int>(moves.size()), 1);
  // On to the first blend, a tick at a time.
  while (controller->currentPiece().kind() != arm::PathPiece::Kind::Blend && t < 30.0) {
    t += 1e-3;
    controller->update(zero, zero, zero, /*followed=*/true, t);
  }
  if (controller->currentPiece().kind() != arm::PathPiece::Kind::Blend) state.SkipWithError("no blend reached");
  for (auto _ : state) {  // the same instant of the blend every time: its time does not advance
    benchmark::DoNotOptimize(controller->update(zero, zero, zero, /*followed=*/true, t));
  }
  if (controller->mode() != arm::ControllerMode::Moving) state.SkipWithError("the controller stopped moving");
}
BENCHMARK(BM_ControllerTickInAProgram);

void BM_PlantStepRigidBody(benchmark::State& state) {
  const auto model = arm::makeDynamicsModel(physicalConfig().dynamics);
  arm::JointState s;
  s.position_rad = {0.3, -0.6, 0.4};
  const arm::JointVector torque(1.0, 0.5, 0.05);
  for (auto _ : state) {
    model->step(s, torque);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_PlantStepRigidBody);

void BM_PlantStepSeed(benchmark::State& state) {
  arm::SeedModel model(config().dynamics.seed);
  arm::JointState s;
  const arm::JointVector torque(1.0, 0.5, 0.05);
  for (auto _ : state) {
    model.step(s, torque);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_PlantStepSeed);

void BM_OdriveEncodeSetInputTorque(benchmark::State& state) {
  float torque = 1.25f;
  for (auto _ : state) {
    benchmark::DoNotOptimize(torque);
    benchmark::DoNotOptimize(arm::can::odrive::encodeSetInputTorque(1, torque));
  }
}
BENCHMARK(BM_OdriveEncodeSetInputTorque);

void BM_OdriveDecodeEncoderEstimates(benchmark::State& state) {
  const arm::can::CanFrame frame = arm::can::odrive::encodeEncoderEstimates(2, {0.25f, -1.5f});
  for (auto _ : state) {
    benchmark::DoNotOptimize(frame);
    benchmark::DoNotOptimize(arm::can::odrive::decodeEncoderEstimates(frame));
  }
}
BENCHMARK(BM_OdriveDecodeEncoderEstimates);

arm::joint_state_t sampleState() {
  arm::joint_state_t m{};
  m.utime = 1'700'000'000'000'000;
  m.seq = 12345;
  m.command_seq = 12344;
  m.num_joints = 3;
  m.position = {0.1, -0.2, 0.3};
  m.velocity = {0.01, 0.02, -0.03};
  m.torque = {1.0, 0.5, 0.05};
  return m;
}

void BM_JointStateEncode(benchmark::State& state) {
  const arm::joint_state_t m = sampleState();
  std::vector<uint8_t> buffer(static_cast<size_t>(m.getEncodedSize()));
  for (auto _ : state) {
    benchmark::DoNotOptimize(m.encode(buffer.data(), 0, static_cast<int>(buffer.size())));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_JointStateEncode);

// As the controller does it: layout check, decode into a kept message, value check.
void BM_JointStateDecodeChecked(benchmark::State& state) {
  const arm::joint_state_t m = sampleState();
  std::vector<uint8_t> buffer(static_cast<size_t>(m.getEncodedSize()));
  m.encode(buffer.data(), 0, static_cast<int>(buffer.size()));
  arm::joint_state_t kept = m;
  for (auto _ : state) {
    benchmark::DoNotOptimize(arm::decodeChecked(kept, buffer.data(), buffer.size()));
    benchmark::DoNotOptimize(arm::check(kept));
  }
}
BENCHMARK(BM_JointStateDecodeChecked);

arm::joint_command_t sampleCommand() {
  arm::joint_command_t m{};
  m.utime = 1'700'000'000'000'000;
  m.seq = 12345;
  m.state_seq = 12345;
  arm::sizeForTheArm(m);
  m.torque = {1.0, 0.5, 0.05};
  return m;
}

void BM_JointCommandEncode(benchmark::State& state) {
  const arm::joint_command_t m = sampleCommand();
  std::vector<uint8_t> buffer(static_cast<size_t>(m.getEncodedSize()));
  for (auto _ : state) {
    benchmark::DoNotOptimize(m.encode(buffer.data(), 0, static_cast<int>(buffer.size())));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_JointCommandEncode);

void BM_JointCommandDecodeChecked(benchmark::State& state) {
  const arm::joint_command_t m = sampleCommand();
  std::vector<uint8_t> buffer(static_cast<size_t>(m.getEncodedSize()));
  m.encode(buffer.data(), 0, static_cast<int>(buffer.size()));
  arm::joint_command_t kept = m;
  for (auto _ : state) {
    benchmark::DoNotOptimize(arm::decodeChecked(kept, buffer.data(), buffer.size()));
    benchmark::DoNotOptimize(arm::check(kept));
  }
}
BENCHMARK(BM_JointCommandDecodeChecked);

// Signed messages ([security] key_file): the MAC each sender adds and each receiver checks, on a key in a
// temporary file that lives as long as the benchmark.
class BenchKey {
 public:
  BenchKey() {
    char pattern[] = "/tmp/arm-bench-key.XXXXXX";
    const int fd = mkstemp(pattern);
    const std::string bytes(32, '\x5a');
    if (fd < 0 || write(fd, bytes.data(), bytes.size()) != 32) std::abort();
    close(fd);
    path_ = pattern;
    config_.key_file = path_;
    spdlog::set_level(spdlog::level::off);  // the forgery benchmark's rejections
  }
  ~BenchKey() { std::remove(path_.c_str()); }
  const arm::SecurityConfig& config() const { return config_; }

 private:
  std::string path_;
  arm::SecurityConfig config_;
};

std::vector<uint8_t> encodedCommand() {
  const arm::joint_command_t m = sampleCommand();
  std::vector<uint8_t> buffer(static_cast<size_t>(m.getEncodedSize()));
  m.encode(buffer.data(), 0, static_cast<int>(buffer.size()));
  return buffer;
}

void BM_SealJointCommand(benchmark::State& state) {
  const BenchKey key;
  arm::MessageAuth sender(key.config(), {"ARM_COMMAND"});
  std::vector<uint8_t> buffer = encodedCommand();
  for (auto _ : state) {
    benchmark::DoNotOptimize(sender.seal("ARM_COMMAND", buffer.data(), buffer.size()));
    benchmark::ClobberMemory();
  }
  state.SetLabel(std::to_string(buffer.size()) + " bytes");
}
BENCHMARK(BM_SealJointCommand);

// A receiver's check of a genuine message needs a new counter each time: seal and check together.
void BM_SealAndCheckJointCommand(benchmark::State& state) {
  const BenchKey key;
  arm::MessageAuth sender(key.config(), {"ARM_COMMAND"});
  arm::MessageAuth receiver(key.config(), {"ARM_COMMAND"});
  std::vector<uint8_t> buffer = encodedCommand();
  for (auto _ : state) {
    sender.seal("ARM_COMMAND", buffer.data(), buffer.size());
    benchmark::DoNotOptimize(receiver.check("ARM_COMMAND", buffer.data(), buffer.size()));
  }
}
BENCHMARK(BM_SealAndCheckJointCommand);

// What each message of a flood of forgeries costs the receiver: one MAC, then the rejection is counted.
void BM_CheckForgedJointCommand(benchmark::State& state) {
  const BenchKey key;
  arm::MessageAuth receiver(key.config(), {"ARM_COMMAND"});
  std::vector<uint8_t> buffer = encodedCommand();
  for (size_t i = buffer.size() - arm::kAuthBytes; i < buffer.size(); ++i) buffer[i] = static_cast<uint8_t>(i);
  for (auto _ : state) benchmark::DoNotOptimize(receiver.check("ARM_COMMAND", buffer.data(), buffer.size()));
}
BENCHMARK(BM_CheckForgedJointCommand);

}  // namespace

BENCHMARK_MAIN();
