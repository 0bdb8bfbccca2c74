#pragma once
// arm-sim's batch run: arm-plant's and arm-controller's nodes in this one process, on one in-memory LCM
// ("memq://"), exchanging the same messages as the processes do, in lockstep on a simulated clock. Nothing
// waits for the machine's clock, so a run is as fast as the nodes and LCM go, and the same every time.
// Every message goes into an LCM log, as lcm-logger writes it, which armctl plot and log2csv read.
#include <arm/joint_command_t.hpp>
#include <arm/joint_state_t.hpp>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "arm_config/config.hpp"
#include "scenario.hpp"

namespace arm::sim {

struct MoveOutcome {
  std::string move;     // ScenarioMove::describe()
  bool reached = false;
  bool rejected = false;
  bool as_expected = false;  // reached, or rejected when the scenario expects that
  std::string message;  // the controller's, when it rejected the move or did not settle in time
  double settle_s = 0;  // simulated seconds from sending it to holding it
};

struct BatchResult {
  std::vector<MoveOutcome> moves;
  int64_t ticks = 0;
  double simulated_s = 0;
  double wall_s = 0;
  int64_t log_failures = 0;  // events the log file did not take: the log is incomplete
  bool allAsExpected() const;
};

class BatchRun {
 public:
  // The plant simulates the arm `plant` describes; the controller has `controller`'s model of it, as two
  // processes with their own config files would. An empty log_path logs nothing. Throws std::runtime_error when
  // the log cannot be written.
  BatchRun(const SystemConfig& plant, const SystemConfig& controller, const std::string& log_path);
  ~BatchRun();
  BatchRun(const BatchRun&) = delete;
  BatchRun& operator=(const BatchRun&) = delete;

  // Sends the move's target, runs until the controller holds it, refuses it or its timeout passes, then dwells.
  MoveOutcome run(const ScenarioMove& move);
  // One period: the state answered, the plant stepped, the statuses that are due.
  void tick();
  // Called after each tick with the state it answered and the command that answered it.
  using Observer = std::function<void(const arm::joint_state_t& state, const arm::joint_command_t& command)>;
  void observe(Observer observer);
  int64_t ticks() const;
  double simulatedS() const;
  int64_t logFailures() const;  // events the log file did not take

 private:
  struct Nodes;
  std::unique_ptr<Nodes> nodes_;
};

// The scenario on one config, as arm-sim runs it.
BatchResult runBatch(const SystemConfig& config, const std::vector<ScenarioMove>& moves, const std::string& log_path);

}  // namespace arm::sim
