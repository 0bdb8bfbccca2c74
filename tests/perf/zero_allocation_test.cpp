// No heap allocation in any loop after start-up: each process's loop body runs a few thousand ticks under a
// counting allocator (tests/allocation_counter) on real LCM (udpm on loopback, a private port) and must count 0.
// LCM's in-process memq:// provider cannot be used: LCM 1.3.1 mallocs a copy of every message it queues.
// The counted region is the loop thread's; LCM's receive thread and the logging thread are outside it.
#include <arm/bridge_status_t.hpp>
#include <arm/joint_command_t.hpp>
#include <arm/plant_status_t.hpp>
#include <arm/joint_target_t.hpp>
#include <arm/motion_command_t.hpp>
#include <arm/pose_target_t.hpp>
#include <arm/program_move_t.hpp>
#include <arm/program_t.hpp>
#include <gtest/gtest.h>
#include <poll.h>

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "arm_can/odrive_cansimple.hpp"
#include "arm_listener/arm_listener.hpp"
#include "arm_loop/clock.hpp"
#include "arm_loop/logging.hpp"
#include "arm_loop/loop_clock.hpp"
#include "arm_math/dynamics_config.hpp"
#include "arm_math/seed_model.hpp"
#include "arm_signing/message_auth.hpp"
#include "arm_system.hpp"
#include "../can/bridge_chain.hpp"
#include "controller_node.hpp"
#include "excitation_message.hpp"
#include "../controller/excitation_fixture.hpp"
#include "mit_emulator.hpp"
#include "odrive_emulator.hpp"
#include "plant_node.hpp"
#include "ring_can_bus.hpp"

namespace arm {
namespace {

using test::CountAllocations;

constexpr int kWarmupTicks = 500;
constexpr int kCountedTicks = 3000;
constexpr int kStatusEveryTicks = 50;  // 20 Hz at 1 kHz, the controller's status rate
constexpr int kPumpTimeout_ms = 2000;  // bounds a broken loop; never reached when it works

// The processes log through the same asynchronous, non-blocking logger as in production.
class LoggingEnvironment : public ::testing::Environment {
 public:
  void SetUp() override { setupLogging("arm_zero_allocation_tests", "info"); }
  void TearDown() override { flushLogging(); }
};
const auto* const kLogging = ::testing::AddGlobalTestEnvironment(new LoggingEnvironment);

// Counts the commands on the bus, so the test knows when the controller has answered (no allocation).
struct CommandWatch {
  int64_t seen = 0;
  explicit CommandWatch(LcmBus& bus, const Channels& channels) {
    bus.subscribe(channels.command, [this](const uint8_t*, size_t, int64_t) { ++seen; });
  }
};

// Handles LCM until `done`; false if it never happens (a bound on a lost message, not a timing assertion).
// A template, not std::function: wrapping the callables would itself allocate inside the counted ticks.
// `handle` runs once before the first poll: on a bus two nodes share, one node's handleLcm() may already have
// taken in what the other must answer, and the socket then has nothing left to wake the poll.
template <class Handle, class Done>
bool pumpUntil(std::initializer_list<LcmBus*> buses, Handle&& handle, Done&& done) {
  const int64_t deadline = monotonicNs() + int64_t{kPumpTimeout_ms} * 1'000'000;
  handle();
  while (!done()) {
    std::array<pollfd, 4> fds{};
    nfds_t n = 0;
    for (LcmBus* bus : buses) fds[n++] = {bus->fileno(), POLLIN, 0};
    if (poll(fds.data(), n, 10) > 0) handle();
    if (monotonicNs() > deadline) return false;
  }
  return true;
}

void sendPoseTarget(LcmBus& bus, const Channels& channels, double x, double y, double alpha) {
  arm::pose_target_t target{};
  target.utime = 1;
  target.x = x;
  target.y = y;
  target.alpha = alpha;
  target.elbow = arm::pose_target_t::ELBOW_DEFAULT;
  Publisher<arm::pose_target_t>(bus, channels.pose_target).publish(target);
}

// Heap allocations over kCountedTicks calls of `tick`, stopping at the first that goes unanswered.
template <class Tick>
int64_t allocationsOver(Tick&& tick) {
  CountAllocations counter;
  for (int i = 0; i < kCountedTicks; ++i) {
    if (!tick()) break;
  }
  return counter.count();
}

void sendJointTarget(LcmBus& bus, const Channels& channels, const JointVector& q) {
  arm::joint_target_t target{};
  target.utime = 1;
  target.num_joints = kNumJoints;
  target.position = {q[0], q[1], q[2]};
  Publisher<arm::joint_target_t>(bus, channels.joint_target).publish(target);
}

SystemConfig configOn(int port, const std::string& file = "") {
  SystemConfig config = file.empty() ? parseConfig("", "defaults") : loadConfigFile(file);
  config.lcm.url = test::privateLcmUrl(port);
  return config;
}

// The free-running plant and the controller, each on its own LCM instance as in their processes, driven one
// tick at a time on a clock the test advances: the plant's tick (step and publish), the controller's state
// handler (trajectory, IK, the joint cascade, publish), the plant's command handler, and both statuses.
class PlantAndController {
 public:
  explicit PlantAndController(int port, const std::string& config_file = "")
      : PlantAndController(configOn(port, config_file)) {}
  explicit PlantAndController(const SystemConfig& config)
      : config_(config),
        channels_(Channels::withPrefix("")),
        plant_bus_(config_.lcm.url),
        bus_(config_.lcm.url),
        plant_(config_, PlantOptions{}, plant_bus_, clock_),
        controller_(config_, bus_, clock_),
        commands_(plant_bus_, channels_) {}

  // One loop tick of both; false if the controller's answer never came.
  bool tick() {
    const int64_t expected = commands_.seen + 1;
    clock_.advance(1'000'000);
    const int64_t now = clock_.monotonicNs();
    plant_.onTick(1, now);
    const bool answered = pumpUntil({&plant_bus_, &bus_}, [&] {
      controller_.handleLcm(now);
      plant_.handleLcm(now);
    }, [&] { return commands_.seen >= expected; });
    if (++ticks_ % kStatusEveryTicks == 0) publishStatuses();
    return answered;
  }
  void publishStatuses() {
    plant_.publishStatus(clock_.monotonicNs());
    controller_.publishStatus(clock_.monotonicNs());
  }

  // Both buses sign and check with a key ([security] key_file), as the processes do with one.
  void sign(const std::string& key_file) {
    config_.security.key_file = key_file;
    authenticateBus(plant_bus_, config_, clock_);
    authenticateBus(bus_, config_, clock_);
  }

  // The plant falls silent for `ms` loop periods: the controller only wakes, and faults past its state timeout.
  void silence(int ms) {
    for (int i = 0; i < ms; ++i) {
      clock_.advance(1'000'000);
      controller_.onWake(clock_.monotonicNs());
      controller_.handleLcm(clock_.monotonicNs());
    }
  }

  LcmBus& bus() { return bus_; }
  const Channels& channels() const { return channels_; }
  PlantNode& plant() { return plant_; }
  ControllerNode& controller() { return controller_; }

 private:
  SystemConfig config_;
  Channels channels_;
  ManualClock clock_;
  LcmBus plant_bus_;
  LcmBus bus_;
  PlantNode plant_;
  ControllerNode controller_;
  CommandWatch commands_;
  int64_t ticks_ = 0;
};

void expectNoAllocationInTheLoops(PlantAndController& loop) {
  for (int i = 0; i < kWarmupTicks; ++i) {
    ASSERT_TRUE(loop.tick()) << "no command answered tick " << i << " of the warm-up";
    // A pose target before the counted ticks: they cover the move (IK every tick), its end and the holding.
    if (i == 100) sendPoseTarget(loop.bus(), loop.channels(), 0.3, 0.1, 0.5236);
  }
  const int64_t allocations = allocationsOver([&] { return loop.tick(); });
  EXPECT_EQ(allocations, 0) << "heap allocations in " << kCountedTicks << " ticks of the plant and controller loops";

  // The ticks did what a loop does: the controller moved the arm to the target and holds it.
  ArmListener listener(loop.bus(), loop.channels());
  loop.publishStatuses();
  ASSERT_TRUE(pumpUntil({&loop.bus()}, [&] { listener.spinOnce(0); },
                        [&] { return listener.hasStatus() && listener.hasPlantStatus(); }));
  EXPECT_EQ(listener.status().mode, "holding") << listener.status().message;
  EXPECT_GE(listener.plantStatus().round_trips, kWarmupTicks + kCountedTicks - 2);
  EXPECT_GE(listener.status().handler_count, kWarmupTicks + kCountedTicks);
}

TEST(ZeroAllocation, PlantAndControllerLoopsAllocateNothingOnceWarm) {
  PlantAndController loop(7890);
  expectNoAllocationInTheLoops(loop);
}

// Signed messages: every state, command and status of the loops sealed and checked, and a signed target.
TEST(ZeroAllocation, SignedLoopsAllocateNothingOnceWarm) {
  PlantAndController loop(7921);
  const std::string key = test::testDirectory("zero_allocation_signed") + "/arm.key";
  writeNewKeyFile(key);
  loop.sign(key);
  expectNoAllocationInTheLoops(loop);
  ASSERT_NE(messageAuthOf(loop.bus()), nullptr);
  EXPECT_GE(messageAuthOf(loop.bus())->counters().accepted, kWarmupTicks + kCountedTicks) << "the states were not checked";
  EXPECT_EQ(messageAuthOf(loop.bus())->counters().bad_mac + messageAuthOf(loop.bus())->counters().unsigned_messages, 0);
}

// A program with blends, an arc and a dwell, its moves starting one after another inside the counted ticks, and a
// name too long for the string's own buffer: the status takes it into its kept capacity.
void sendProgram(LcmBus& bus, const Channels& channels) {
  arm::program_t program{};
  program.utime = 2;
  program.name = "a program whose name does not fit in a short string";
  // Short moves from the stretched arm, so that the counted ticks run through a blend and the dwell into the arc.
  const double moves[4][3] = {{0.37, 0.05, 0.2}, {0.33, 0.10, 0.35}, {0.26, 0.15, 0.55}, {0.30, 0.05, 0.3}};
  for (const auto& target : moves) {
    arm::program_move_t m{};
    m.kind = &target == &moves[2] ? arm::program_move_t::ARC : arm::program_move_t::POSE;
    for (int i = 0; i < 3; ++i) m.target[i] = target[i];
    m.via[0] = 0.30;
    m.via[1] = 0.14;
    m.elbow = arm::pose_target_t::ELBOW_DEFAULT;
    m.speed = 1.0;
    m.blend_radius = 0.02;
    m.dwell_s = &target == &moves[1] ? 0.1 : 0.0;
    program.moves.push_back(m);
  }
  program.num_moves = static_cast<int32_t>(program.moves.size());
  Publisher<arm::program_t>(bus, channels.program).publish(program);
}

// An override of 70 % before the counted ticks: the ramps of the rate run inside them.
void sendSpeedOverride(LcmBus& bus, const Channels& channels) {
  arm::motion_command_t speed{};
  speed.utime = 3;
  speed.action = arm::motion_command_t::SET_SPEED;
  speed.speed = 0.7;
  Publisher<arm::motion_command_t>(bus, channels.motion).publish(speed);
}

TEST(ZeroAllocation, AProgramWithBlendsAndASpeedOverrideAllocatesNothingOnceWarm) {
  PlantAndController loop(7893);
  for (int i = 0; i < kWarmupTicks; ++i) {
    ASSERT_TRUE(loop.tick()) << "no command answered tick " << i << " of the warm-up";
    if (i == 100) sendProgram(loop.bus(), loop.channels());
    if (i == 200) sendSpeedOverride(loop.bus(), loop.channels());
  }
  const int64_t allocations = allocationsOver([&] { return loop.tick(); });
  EXPECT_EQ(allocations, 0) << "heap allocations in " << kCountedTicks << " ticks of a program";

  ArmListener listener(loop.bus(), loop.channels());
  loop.publishStatuses();
  ASSERT_TRUE(pumpUntil({&loop.bus()}, [&] { listener.spinOnce(0); }, [&] { return listener.hasStatus(); }));
  EXPECT_EQ(listener.status().target_type, arm::controller_status_t::TARGET_PROGRAM) << listener.status().message;
  EXPECT_GE(listener.status().program_move, 3) << "the counted ticks ran through a blend and a dwell into the arc";
  EXPECT_DOUBLE_EQ(listener.status().speed_override, 0.7);
}

// An excitation played under computed torque (its feed-forward from the series) at a speed override: the counted
// ticks run inside it, and the status shows it with its name.
TEST(ZeroAllocation, AnExcitationAtASpeedOverrideAllocatesNothingOnceWarm) {
  PlantAndController loop(7926, ARM_PHYSICAL_CONFIG);
  for (int i = 0; i < kWarmupTicks; ++i) {
    ASSERT_TRUE(loop.tick()) << "no command answered tick " << i << " of the warm-up";
    if (i == 10) sendJointTarget(loop.bus(), loop.channels(), JointVector::Zero());  // held, at rest, at its start
    if (i == 400) {
      const auto message = arm::armctl::toExcitationMessage(arm::test::smallExcitation(JointVector::Zero()),
                                                       "an excitation whose name does not fit in a short string", 2);
      arm::armctl::publishExcitation(loop.bus(), loop.channels(), message);
    }
    if (i == 450) sendSpeedOverride(loop.bus(), loop.channels());
  }
  const int64_t allocations = allocationsOver([&] { return loop.tick(); });
  EXPECT_EQ(allocations, 0) << "heap allocations in " << kCountedTicks << " ticks of an excitation";

  ArmListener listener(loop.bus(), loop.channels());
  loop.publishStatuses();
  ASSERT_TRUE(pumpUntil({&loop.bus()}, [&] { listener.spinOnce(0); }, [&] { return listener.hasStatus(); }));
  EXPECT_EQ(listener.status().target_type, arm::controller_status_t::TARGET_EXCITATION)
      << listener.status().message << " / " << listener.status().last_rejection;
  EXPECT_EQ(listener.status().mode, "moving");
  EXPECT_GT(listener.status().trajectory_progress, 0.1);
  EXPECT_EQ(listener.status().program_name, "an excitation whose name does not fit in a short string");
  EXPECT_DOUBLE_EQ(listener.status().speed_override, 0.7);
}

// ARM_STATE goes stale in the middle of a move and comes back: the fault, its status, and the move planned again
// from where the arm is (MotionController::prepare, before the tick) allocate nothing once a first fault has warmed
// them, nor does the plant's command link timing out and coming back. The statuses' words are made from codes into
// kept capacity.
TEST(ZeroAllocation, AStaleStateAndTheMovePlannedAgainAllocateNothingOnceWarm) {
  const int silent_ms = 80;  // past controller.state_timeout_ms (50)
  // The plant's command link times out in the silence too, and comes back: its status picks a text made at start.
  PlantAndController loop(configOn(7899));
  for (int i = 0; i < kWarmupTicks; ++i) {
    ASSERT_TRUE(loop.tick()) << "no command answered tick " << i << " of the warm-up";
    if (i == 100) sendPoseTarget(loop.bus(), loop.channels(), 0.3, 0.1, 0.5236);
    if (i == 200) loop.silence(silent_ms);
  }
  int ticks = 0;
  const int64_t allocations = allocationsOver([&] {
    if (++ticks == 100) loop.silence(silent_ms);
    return loop.tick();
  });
  EXPECT_EQ(allocations, 0) << "heap allocations in " << kCountedTicks << " ticks with a stale state and a resume";

  ArmListener listener(loop.bus(), loop.channels());
  loop.publishStatuses();
  ASSERT_TRUE(pumpUntil({&loop.bus()}, [&] { listener.spinOnce(0); }, [&] {
    return listener.hasStatus() && listener.hasPlantStatus();
  }));
  EXPECT_EQ(listener.status().state_timeouts, 2);
  EXPECT_EQ(listener.plantStatus().command_timeouts, 2) << "the plant's link timed out in each silence";
  EXPECT_EQ(listener.status().mode, "holding") << listener.status().message;
  EXPECT_EQ(listener.status().target_type, arm::controller_status_t::TARGET_POSE) << "the move went on after the fault";
}

// The physical arm: the rigid-body plant with its delay line, and the computed-torque controller.
TEST(ZeroAllocation, PhysicalArmLoopsAllocateNothingOnceWarm) {
  PlantAndController loop(7892, ARM_PHYSICAL_CONFIG);
  expectNoAllocationInTheLoops(loop);
}

// The reflex path: the physical arm runs into the plant's wall; the collision trips, its status goes out at once with
// the reflex's words and its log line is written, and the float answers every state while it is latched (the
// statuses too). Once a first collision, its recovery and a move away have warmed them, a second one allocates
// nothing. The operator's recover is outside the counted ticks, as every operator command is.
TEST(ZeroAllocation, ACollisionItsReactionAndTheLatchedStatusesAllocateNothingOnceWarm) {
  SystemConfig config = configOn(7924, ARM_PHYSICAL_CONFIG);
  config.plant.initial_position_rad = {0.5, 0.0, 0.0};  // the tool at (0.35, 0.19)
  config.plant.obstacle.enabled = true;                  // the line y = 0, free space above it
  config.plant.obstacle.point_m = {0.3, 0.0};
  config.plant.obstacle.normal = {0.0, 1.0};
  PlantAndController loop(config);
  auto pose = [&](int64_t utime, double x, double y) {
    arm::pose_target_t target{};
    target.utime = utime;
    target.x = x;
    target.y = y;
    target.elbow = arm::pose_target_t::ELBOW_DEFAULT;
    Publisher<arm::pose_target_t>(loop.bus(), loop.channels().pose_target).publish(target);
  };
  constexpr int kWarm = 6000;
  for (int i = 0; i < kWarm; ++i) {
    ASSERT_TRUE(loop.tick()) << "no command answered tick " << i << " of the warm-up";
    if (i == 100) pose(10, 0.30, -0.10);  // into the wall: the first collision
    if (i == 3000) {
      arm::motion_command_t recover{};
      recover.utime = 20;
      recover.action = arm::motion_command_t::RECOVER;
      Publisher<arm::motion_command_t>(loop.bus(), loop.channels().motion).publish(recover);
    }
    if (i == 3100) pose(30, 0.30, 0.15);           // away from it
    if (i == kWarm - 100) pose(40, 0.30, -0.10);   // and into it again, just before the counted ticks
  }
  const int64_t allocations = allocationsOver([&] { return loop.tick(); });
  EXPECT_EQ(allocations, 0) << "heap allocations in " << kCountedTicks << " ticks of a collision and its reaction";

  ArmListener listener(loop.bus(), loop.channels());
  loop.publishStatuses();
  ASSERT_TRUE(pumpUntil({&loop.bus()}, [&] { listener.spinOnce(0); }, [&] { return listener.hasStatus(); }));
  const auto& s = listener.status();
  EXPECT_EQ(s.reflex, "collision") << s.message;
  EXPECT_EQ(s.reflex_reaction, "float");
  EXPECT_EQ(s.reflex_unit, "N m");
  EXPECT_EQ(s.mode, "fault");
  EXPECT_GT(s.reflex_utime, 0);
  EXPECT_EQ(s.motion_utime, 20) << "the first collision was recovered from";
  EXPECT_FALSE(s.motion_refused) << s.motion_reply;
  EXPECT_EQ(s.targets_accepted, 3) << "into the wall, away, into it again";
}


// The bridge's side of one tick with the controller answering its state over LCM, and every kStatusEveryTicks
// both statuses: false if the answer never came.
bool bridgeAndControllerTick(test::BridgeChain<can::testing::RingCanPair>& chain, ControllerNode& controller,
                             const CommandWatch& commands, int64_t now, int64_t tick) {
  const int64_t expected = commands.seen + 1;
  bool answered = false;
  chain.bridgeStep(now, [&] {
    answered = pumpUntil({&chain.lcm}, [&] {
      chain.bridge.handleLcm(now);
      controller.handleLcm(now);
    }, [&] { return commands.seen >= expected; });
  });
  if (tick % kStatusEveryTicks == 0) {
    chain.bridge.publishStatus(now);
    controller.publishStatus(now);
  }
  return answered;
}

// arm-bridge between the controller (LCM) and the plant's emulated ODrive axes (CAN, through fixed rings), on a
// clock the test advances by 1 ms a tick.
struct OdriveBridgeLoop {
  explicit OdriveBridgeLoop(int port)
      : config(configOn(port)),
        chain(config, config.lcm.url),
        drives(config.plant.can, config.can, chain.can.b, config.limits.velocity_max_rad_s),
        model(config.dynamics.seed),
        controller(config, chain.lcm, chain.clock),
        commands(chain.lcm, channels) {}

  // The drives' millisecond: the frames they were sent, the arm's step, their encoder estimates, their torque reports
  // (Get_Torques, every plant.can.torques_msg_rate_ms: ARM_DRIVE_TORQUE from the bridge) and heartbeats.
  void drivesStep() {
    chain.clock.advance(1'000'000);
    now = chain.clock.monotonicNs();
    can::CanFrame frame;
    while (chain.can.b.receive(frame)) drives.onFrame(frame, now);
    const JointVector torque = drives.update(now);
    model.step(plant, torque);
    drives.sendEncoderEstimates(plant);
    drives.sendTorqueReports(torque, 1'000'000);
    if (now >= next_heartbeat) {
      next_heartbeat += 100'000'000;
      drives.sendHeartbeats();
    }
  }
  // One tick of the whole loop; false if the controller's answer never came.
  bool tick() {
    drivesStep();
    return bridgeAndControllerTick(chain, controller, commands, now, ++ticks);
  }

  SystemConfig config;
  Channels channels = Channels::withPrefix("");
  test::BridgeChain<can::testing::RingCanPair> chain;
  LcmBus& bus = chain.lcm;
  BridgeNode& bridge = chain.bridge;
  OdriveEmulator drives;
  SeedModel model;
  JointState plant;
  ControllerNode controller;
  CommandWatch commands;
  int64_t now = chain.clock.monotonicNs();
  int64_t next_heartbeat = now;
  int64_t ticks = 0;
};

// The bridge and the controller over emulated ODrive axes: CAN receive and ARM_STATE, the controller's answer, the
// torque frames, the watchdog tick and the status.
TEST(ZeroAllocation, BridgeAndDriveEmulatorLoopsAllocateNothingOnceWarm) {
  OdriveBridgeLoop loop(7891);
  BridgeNode& bridge = loop.bridge;
  LcmBus& bus = loop.bus;
  const Channels& channels = loop.channels;
  const SystemConfig& config = loop.config;
  int64_t& now = loop.now;
  auto tick = [&] { return loop.tick(); };
  can::testing::RingCanPair& can = loop.chain.can;

  bridge.start(now);
  for (int i = 0; i < kWarmupTicks; ++i) {
    ASSERT_TRUE(tick()) << "no command answered tick " << i << " of the warm-up; bridge: " << bridge.message();
    if (i == 100) sendPoseTarget(bus, channels, 0.3, 0.1, 0.5236);
  }
  ASSERT_EQ(bridge.state(), BridgeState::Armed) << bridge.message();
  const int64_t reports_before = bridge.torqueReports();
  const int64_t allocations = allocationsOver(tick);
  EXPECT_EQ(allocations, 0) << "heap allocations in " << kCountedTicks << " ticks of the bridge and emulator loops";
  EXPECT_EQ(bridge.state(), BridgeState::Armed) << bridge.message();
  EXPECT_GE(bridge.torqueReports() - reports_before, kNumJoints * (kCountedTicks / 10 - 1)) << "ARM_DRIVE_TORQUE flowed";

  // The error path: a drive reports an axis error (an e-stop), the bridge faults once, and from then on the
  // loop and its status (with the error's text) allocate nothing either.
  ASSERT_TRUE(can.a.send(can::odrive::encodeEstop(static_cast<uint8_t>(config.can.node_ids[1]))));
  for (int i = 0; i < 200; ++i) ASSERT_TRUE(tick()) << "no command answered tick " << i << " after the e-stop";
  ASSERT_EQ(bridge.state(), BridgeState::Fault) << bridge.message();
  ASSERT_NE(bridge.axis(1).errors, 0u);
  const int64_t fault_allocations = allocationsOver(tick);
  EXPECT_EQ(fault_allocations, 0) << "heap allocations in " << kCountedTicks << " ticks with an axis in error";
  ArmListener listener(bus, channels);
  bridge.publishStatus(now);
  ASSERT_TRUE(pumpUntil({&bus}, [&] { listener.spinOnce(0); }, [&] { return listener.hasBridgeStatus(); }));
  EXPECT_GE(listener.bridgeStatus().round_trips, kWarmupTicks + 2 * kCountedTicks);
  EXPECT_EQ(listener.bridgeStatus().commands_received, listener.bridgeStatus().states_published);
  EXPECT_EQ(listener.bridgeStatus().state, "fault");
  EXPECT_NE(listener.bridgeStatus().axis_error_text[1].find("ESTOP_REQUESTED"), std::string::npos)
      << listener.bridgeStatus().axis_error_text[1];
}

// A controller answering each state a tick late (its command reaches the bridge after the next state), past the
// worst case the config's loops are made for (0 ticks): the bridge's own loop_delay reflex trips, every drive goes
// into its own position hold, and the controller latches loop_delay on the state's reflex_hold. The trip, its log
// line, the hold's frames and the statuses allocate nothing.
TEST(ZeroAllocation, TheBridgesOwnHoldOnLateAnswersAllocatesNothingOnceWarm) {
  OdriveBridgeLoop loop(7925);
  BridgeNode& bridge = loop.bridge;
  ControllerNode& controller = loop.controller;
  LcmBus& bus = loop.bus;
  const Channels& channels = loop.channels;
  int64_t& now = loop.now;
  auto tick = [&] { return loop.tick(); };
  // A starved controller: the drives report three times before it answers, so two intervals in three run on an
  // answer to a state older than the one they start from.
  auto starvedTick = [&]() -> bool {
    for (int i = 0; i < 2; ++i) {
      loop.drivesStep();
      bridge.receiveFrames(now);
      bridge.onTick(now);
    }
    return loop.tick();
  };

  bridge.start(now);
  for (int i = 0; i < kWarmupTicks; ++i) {
    ASSERT_TRUE(tick()) << "no command answered tick " << i << " of the warm-up; bridge: " << bridge.message();
  }
  ASSERT_EQ(bridge.state(), BridgeState::Armed) << bridge.message();
  ASSERT_FALSE(bridge.ownHold().holding());
  const int64_t allocations = allocationsOver(starvedTick);
  EXPECT_EQ(allocations, 0) << "heap allocations in " << kCountedTicks << " ticks of late answers and the own hold";
  EXPECT_TRUE(bridge.ownHold().holding());
  EXPECT_EQ(bridge.ownHold().watch().trips(), 1);
  ArmListener listener(bus, channels);
  bridge.publishStatus(now);
  controller.publishStatus(now);
  ASSERT_TRUE(pumpUntil({&bus}, [&] { listener.spinOnce(0); },
                        [&] { return listener.hasBridgeStatus() && listener.hasStatus(); }));
  EXPECT_EQ(listener.bridgeStatus().reflex, "loop_delay");
  EXPECT_EQ(listener.bridgeStatus().loop_delay_trips, 1);
  EXPECT_EQ(listener.status().reflex, "loop_delay") << listener.status().message;
}

// The CAN interface down under drives that are polled every tick: each tick's poll fails (ENETDOWN) and the bridge
// checks its link again. Once faulted for it, that check compares fault codes and words nothing: the loop and its
// status allocate nothing while the link stays down.
TEST(ZeroAllocation, BridgeWithItsCanInterfaceDownAllocatesNothingOnceFaulted) {
  SystemConfig config = parseConfig("[can]\nprotocol = \"mit\"\n", "mit-drives");
  config.lcm.url = test::privateLcmUrl(7923);
  test::BridgeChain<can::testing::RingCanPair> chain(config, config.lcm.url);
  BridgeNode& bridge = chain.bridge;
  int64_t now = chain.clock.monotonicNs();
  int64_t ticks = 0;
  auto tick = [&]() -> bool {
    now += 1'000'000;
    bridge.receiveFrames(now);
    bridge.onTick(now);
    if (++ticks % kStatusEveryTicks == 0) bridge.publishStatus(now);
    return true;
  };
  bridge.arm(now);
  chain.can.bridge.setLinkDown(true);
  for (int i = 0; i < kWarmupTicks; ++i) tick();
  ASSERT_EQ(bridge.state(), BridgeState::Fault) << bridge.message();
  ASSERT_EQ(bridge.fault().code, FaultCode::CanDown) << bridge.message();
  const int64_t allocations = allocationsOver(tick);
  EXPECT_EQ(allocations, 0) << "heap allocations in " << kCountedTicks << " ticks with the CAN interface down";
  EXPECT_NE(bridge.message().find("is down (ENETDOWN"), std::string::npos) << bridge.message();
}

// The counter itself: an allocation in the counted region is seen, whichever allocator it goes through.
void* volatile g_escape = nullptr;  // keeps the compiler from eliding a new/delete or malloc/free pair

TEST(ZeroAllocation, TheCounterSeesNewMallocAndStringGrowth) {
  CountAllocations counter;
  auto* number = new int(7);
  g_escape = number;
  delete number;
  void* block = std::malloc(64);
  g_escape = block;
  std::free(block);
  std::string text = "a string longer than the small-string buffer of libstdc++";
  g_escape = text.data();
  std::vector<double> values;
  values.push_back(1.0);
  g_escape = values.data();
  EXPECT_EQ(counter.count(), 4);
}

// The largest allocation, which the message checks use to show that hostile lengths allocate nothing huge.
TEST(ZeroAllocation, TheCounterKeepsTheLargestAllocationOfEachScope) {
  CountAllocations outer;
  {
    CountAllocations inner;
    void* block = std::malloc(5000);
    g_escape = block;
    std::free(block);
    EXPECT_EQ(inner.largest(), 5000u);
  }
  EXPECT_EQ(outer.largest(), 5000u);
  const CountAllocations later;
  EXPECT_EQ(later.largest(), 0u);
}

// The same over MIT-mode drives, with the controller handing its PD to them (drive-side impedance): the rounds of
// polls and answers, the impedance commands through the gate and the codec, the emulator's law.
TEST(ZeroAllocation, BridgeOverMitDrivesWithDriveImpedanceAllocatesNothingOnceWarm) {
  SystemConfig config = loadConfigFile(ARM_PHYSICAL_CONFIG,
                          {"can.protocol = \"mit\"", "controller.computed_torque.drive_impedance = true",
                           "can.mit.models = [\"custom\", \"custom\", \"custom\"]",
                           "can.mit.custom.kp_max = [1000.0, 500.0, 500.0]", "can.mit.custom.kd_max = [50.0, 10.0, 5.0]",
                           "plant.actuation_delay_us = 0.0"});
  config.lcm.url = test::privateLcmUrl(7898);
  const Channels channels = Channels::withPrefix("");
  test::BridgeChain<can::testing::RingCanPair> chain(config, config.lcm.url);
  LcmBus& bus = chain.lcm;
  can::testing::RingCanPair& can = chain.can;
  ManualClock& clock = chain.clock;
  BridgeNode& bridge = chain.bridge;
  MitEmulator drives(config.plant.can, config.can, can.b, config.plant.torque_limit_Nm);
  const std::unique_ptr<DynamicsModel> model = makeDynamicsModel(config.dynamics);
  JointState plant;
  plant.position_rad = JointVector(-1.5707963267948966, 0.0, 0.0);  // hanging at rest
  ControllerNode controller(config, bus, clock);
  CommandWatch commands(bus, channels);

  int64_t now = clock.monotonicNs();
  int64_t ticks = 0;
  auto tick = [&]() -> bool {
    clock.advance(1'000'000);
    now = clock.monotonicNs();
    can::CanFrame frame;
    while (can.b.receive(frame)) drives.onFrame(frame, now);
    drives.sendAnswers(plant);
    const ActuatorCommand actuation = drives.actuation(now);
    model->step(plant, actuation.effortAt(plant.position_rad, plant.velocity_rad_s)
                           .cwiseMax(-config.plant.torque_limit_Nm).cwiseMin(config.plant.torque_limit_Nm));
    return bridgeAndControllerTick(chain, controller, commands, now, ++ticks);
  };

  bridge.arm(now);
  for (int i = 0; i < kWarmupTicks; ++i) {
    ASSERT_TRUE(tick()) << "no command answered tick " << i << " of the warm-up; bridge: " << bridge.message();
    if (i == 100) sendJointTarget(bus, channels, JointVector(0.8, -1.0, 0.5));
  }
  ASSERT_EQ(bridge.state(), BridgeState::Armed) << bridge.message();
  const int64_t allocations = allocationsOver(tick);
  EXPECT_EQ(allocations, 0) << "heap allocations in " << kCountedTicks << " ticks of the bridge over MIT drives";
  EXPECT_EQ(bridge.state(), BridgeState::Armed) << bridge.message();
  ArmListener listener(bus, channels);
  bridge.publishStatus(now);
  ASSERT_TRUE(pumpUntil({&bus}, [&] { listener.spinOnce(0); }, [&] { return listener.hasBridgeStatus(); }));
  EXPECT_EQ(listener.bridgeStatus().commands_unexpressible, 0);
  EXPECT_GT(listener.bridgeStatus().commands_received, kWarmupTicks);
}

}  // namespace
}  // namespace arm
