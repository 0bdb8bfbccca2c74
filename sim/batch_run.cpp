#include "batch_run.hpp"

#include <arm/controller_status_t.hpp>
#include <arm/joint_target_t.hpp>
#include <arm/pose_target_t.hpp>
#include <lcm/eventlog.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "arm_lcm/channels.hpp"
#include "arm_lcm/lcm_bus.hpp"
#include "arm_lcm/message_checks.hpp"
#include "arm_lcm/status_checks.hpp"
#include "arm_loop/clock.hpp"
#include "arm_loop/loop_clock.hpp"
#include "controller_node.hpp"
#include "plant_node.hpp"

namespace arm::sim {

struct BatchRun::Nodes {
  // Every message on the arm's channels, stamped with the simulated clock, as lcm-logger would have logged it.
  class LogWriter {
   public:
    LogWriter(const std::string& path, LcmBus& bus, const Channels& channels, const ClockSource& clock)
        : log_(lcm_eventlog_create(path.c_str(), "w")), clock_(clock) {
      if (log_ == nullptr) throw std::runtime_error("arm-sim: cannot write the LCM log " + path);
      for (const std::string* channel : {&channels.state, &channels.command, &channels.pose_target, &channels.joint_target,
                                         &channels.controller_status, &channels.plant_status}) {
        bus.subscribe(*channel, [this, name = *channel](const uint8_t* data, size_t size, int64_t) { write(name, data, size); },
                      LcmBus::Delivery::Each);
      }
    }
    ~LogWriter() { lcm_eventlog_destroy(log_); }
    LogWriter(const LogWriter&) = delete;
    LogWriter& operator=(const LogWriter&) = delete;
    int64_t failures() const { return failures_; }  // events the file did not take (a full disk, say)

   private:
    void write(const std::string& channel, const uint8_t* data, size_t size) {
      lcm_eventlog_event_t event{};
      event.timestamp = clock_.wallUtime();
      event.channellen = static_cast<int32_t>(channel.size());
      event.datalen = static_cast<int32_t>(size);
      event.channel = const_cast<char*>(channel.c_str());
      event.data = const_cast<uint8_t*>(data);
      if (lcm_eventlog_write_event(log_, &event) != 0) ++failures_;
    }
    lcm_eventlog_t* log_;
    const ClockSource& clock_;
    int64_t failures_ = 0;
  };

  Nodes(const SystemConfig& plant_config, const SystemConfig& controller_config, const std::string& log_path)
      : config(controller_config),
        channels(Channels::withPrefix(controller_config.lcm.channel_prefix)),
        period_ns(static_cast<int64_t>(std::llround(controller_config.loop.period_s() * 1e9))),
        plant_status_period_ns(static_cast<int64_t>(std::llround(1e9 / plant_config.plant.status_rate_hz))),
        bus("memq://"),
        log(log_path.empty() ? nullptr : std::make_unique<LogWriter>(log_path, bus, channels, clock)),
        plant(plant_config, PlantOptions{true}, bus, clock),
        controller(controller_config, bus, clock),
        pose_publisher(bus, channels.pose_target),
        joint_publisher(bus, channels.joint_target) {
    if (plant_config.loop.rate_hz != controller_config.loop.rate_hz) {
      throw std::invalid_argument("arm-sim: the plant and the controller must share loop.rate_hz");
    }
    bus.subscribe(channels.controller_status, [this](const uint8_t* data, size_t size, int64_t) {
      has_status = decodeChecked(status, data, size) || has_status;
    }, LcmBus::Delivery::Each);
    bus.subscribe(channels.state, [this](const uint8_t* data, size_t size, int64_t) {
      if (observer) decodeChecked(state, data, size);
    }, LcmBus::Delivery::Each);
    bus.subscribe(channels.command, [this](const uint8_t* data, size_t size, int64_t) {
      if (observer) decodeChecked(command, data, size);
    }, LcmBus::Delivery::Each);
    // One message a call, whatever the machine's timing, so that every run takes the same steps.
    bus.setCatchUpAge(std::numeric_limits<int64_t>::max());
    plant.start(clock.monotonicNs());
    controller.startStatusSchedule(clock.monotonicNs());  // the controller's own, as in its process
    next_plant_status_ns = clock.monotonicNs() + plant_status_period_ns;
  }

  // What the processes' loops do in one period: the messages of one lockstep exchange, then the clock moves
  // on and the timers that are due run.
  void tick() {
    const int64_t now = clock.monotonicNs();
    const int64_t seq = plant.seq();
    // Both nodes share the bus, so either's call may take in the other's message: both take this tick's time
    // first. Then one message at a time, until the plant has stepped or nothing is left to answer; the controller
    // answers what each took in.
    controller.handleLcm(now, 0);
    plant.handleLcm(now, 0);
    while (plant.seq() == seq && plant.handleLcm(now, 1) > 0) controller.answerWakeUp();
    ++ticks;
    if (observer) observer(state, command);
    clock.advance(period_ns);
    const int64_t later = clock.monotonicNs();
    controller.onWake(later);  // its freshness check, and its status when no state has sent it
    plant.onTick(1, later);
    if (later >= next_plant_status_ns) {
      plant.publishStatus(later);
      while (next_plant_status_ns <= later) next_plant_status_ns += plant_status_period_ns;
    }
  }

  bool settled(int64_t id) const {
    return has_status && ((status.target_utime == id && status.mode == "holding") || status.last_rejected_utime == id);
  }

  int64_t send(const ScenarioMove& move) {
    const int64_t id = clock.wallUtime();  // the simulated wall clock: a new id per move, as armctl's are
    if (move.kind == ScenarioMove::Kind::Pose) {
      arm::pose_target_t t{};
      t.utime = id;
      t.x = move.x_m;
      t.y = move.y_m;
      t.alpha = move.alpha_rad;
      t.elbow = move.elbow;
      pose_publisher.publish(t);
    } else {
      arm::joint_target_t t{};
      t.utime = id;
      t.num_joints = kNumJoints;
      t.position.assign(move.q_rad.data(), move.q_rad.data() + kNumJoints);
      joint_publisher.publish(t);
    }
    return id;
  }

  SystemConfig config;
  Channels channels;
  int64_t period_ns;
  int64_t plant_status_period_ns;
  ManualClock clock;
  LcmBus bus;
  std::unique_ptr<LogWriter> log;
  PlantNode plant;
  ControllerNode controller;
  Publisher<arm::pose_target_t> pose_publisher;
  Publisher<arm::joint_target_t> joint_publisher;
  arm::controller_status_t status;
  bool has_status = false;
  arm::joint_state_t state;
  arm::joint_command_t command;
  Observer observer;
  int64_t ticks = 0;
  int64_t next_plant_status_ns = 0;
};

BatchRun::BatchRun(const SystemConfig& plant, const SystemConfig& controller, const std::string& log_path)
    : nodes_(std::make_unique<Nodes>(plant, controller, log_path)) {}
BatchRun::~BatchRun() = default;

void BatchRun::tick() { nodes_->tick(); }
void BatchRun::observe(Observer observer) { nodes_->observer = std::move(observer); }
int64_t BatchRun::ticks() const { return nodes_->ticks; }
int64_t BatchRun::logFailures() const { return nodes_->log ? nodes_->log->failures() : 0; }
double BatchRun::simulatedS() const { return static_cast<double>(nodes_->ticks) * nodes_->config.loop.period_s(); }

MoveOutcome BatchRun::run(const ScenarioMove& move) {
  Nodes& n = *nodes_;
  MoveOutcome outcome;
  outcome.move = move.describe();
  const int64_t id = n.send(move);
  const int64_t sent_ns = n.clock.monotonicNs();
  const auto max_ticks = static_cast<int64_t>(std::ceil(move.timeout_s * 1e9 / static_cast<double>(n.period_ns)));
  for (int64_t t = 0; t < max_ticks && !n.settled(id); ++t) n.tick();
  const arm::controller_status_t& s = n.status;
  outcome.reached = n.has_status && s.target_utime == id && s.mode == "holding";
  outcome.rejected = n.has_status && s.last_rejected_utime == id;
  outcome.as_expected = move.expect_rejection ? outcome.rejected : outcome.reached;
  outcome.settle_s = static_cast<double>(n.clock.monotonicNs() - sent_ns) * 1e-9;
  if (outcome.reached && move.expect_rejection) outcome.message = "reached, though the scenario expects a rejection";
  if (!outcome.reached) {
    outcome.message = !n.has_status ? "no status from the controller"
                      : outcome.rejected
                          ? "rejected: " + s.message
                          : "not settled within " + std::to_string(move.timeout_s) + " s simulated; mode " + s.mode +
                                (s.message.empty() ? "" : ": " + s.message);
  }
  const auto dwell_ticks = static_cast<int64_t>(std::llround(move.dwell_s * 1e9 / static_cast<double>(n.period_ns)));
  for (int64_t t = 0; t < dwell_ticks; ++t) n.tick();
  return outcome;
}

bool BatchResult::allAsExpected() const {
  return std::all_of(moves.begin(), moves.end(), [](const MoveOutcome& m) { return m.as_expected; });
}

BatchResult runBatch(const SystemConfig& config, const std::vector<ScenarioMove>& moves, const std::string& log_path) {
  BatchResult result;
  const int64_t start = monotonicNs();
  {
    BatchRun run(config, config, log_path);
    for (const ScenarioMove& move : moves) {
      result.moves.push_back(run.run(move));
      const MoveOutcome& m = result.moves.back();
      if (m.reached) spdlog::info("{}: reached in {:.3f} s", m.move, m.settle_s);
      if (!m.reached && m.as_expected) spdlog::info("{}: {}, as the scenario expects", m.move, m.message);
      if (!m.as_expected) spdlog::warn("{}: {}", m.move, m.message);
    }
    result.ticks = run.ticks();
    result.log_failures = run.logFailures();
    result.simulated_s = run.simulatedS();
  }
  result.wall_s = static_cast<double>(monotonicNs() - start) * 1e-9;
  return result;
}

}  // namespace arm::sim
