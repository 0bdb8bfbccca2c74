#pragma once
// Test fixture: the real arm-plant and arm-controller processes on a private LCM URL, and a probe
// that listens and sends over real LCM. Timeouts here only bound a failing test; no assertion
// depends on how fast the machine is.
#include <arm/excitation_t.hpp>
#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "arm_listener/arm_listener.hpp"
#include "arm_lcm/channels.hpp"
#include "arm_lcm/lcm_bus.hpp"
#include "arm_subprocess/child_process.hpp"
#include "arm_subprocess/run_command.hpp"
#include "test_directory.hpp"

namespace arm::test {

// A distinct port per test, ttl=0: tests may run in parallel and never leave the host.
std::string privateLcmUrl(int port);

class ArmSystem {
 public:
  // channel_prefix: this arm's channels, so that several arms share one URL.
  ArmSystem(const std::string& name, int port, const std::string& channel_prefix = "");

  // The processes and this test's own bus sign and check with these key files ([security]): what the test sends
  // is signed, and the states it hears are checked.
  void useKey(const std::string& key_file, const std::string& accept_key_file = "");

  // The plant joins this URL instead of the test's (a proxy between them, for instance).
  void usePlantUrl(const std::string& url) { plant_url_ = url; }
  // The processes read this config file instead of config/arm.toml.
  void useConfig(const std::string& path) { config_ = path; }
  const std::string& config() const { return config_; }
  // For a free-running test about motion, not about the timeouts: on a shared machine a process can be
  // descheduled for tens of ms, which the default peer timeouts (50 ms, meant for the control loop) would take
  // for a dead peer, and the loop_delay reflex for a loop that cannot be trusted (as it must: it is tested
  // in-process, tests/controller and tests/nodes, and with CPU hogs in the VM, vm.physical_arm_chain).
  static std::vector<std::string> patientPeers() {
    std::vector<std::string> args = loopPatience();
    for (const char* a : {"--set", "controller.state_timeout_ms = 1000", "--set", "plant.command_timeout_ms = 1000"}) {
      args.emplace_back(a);
    }
    return args;
  }
  // Only the loop_delay reflex's patience (the plant's, the controller's): for a free-running test about something
  // else that keeps the default timeouts.
  static std::vector<std::string> loopPatience() {
    return {"--set", "controller.reflexes.loop_delay_window_ticks = 1000",
            "--set", "controller.reflexes.loop_delay_late_states = 999"};
  }
  // In lockstep simulated time waits for every process, so a stall moves nothing; but the controller's state
  // timeout (50 ms, meant for a free-running 1 kHz loop) is wall time, and would take a descheduled plant for a
  // dead one on a busy machine. A test of the timeout itself still sees it trip, a second later.
  static std::vector<std::string> lockstepPatience() { return {"--set", "controller.state_timeout_ms = 1000"}; }
  // A lockstep loop spins as fast as it answers: under SCHED_FIFO (realtime.mode "auto" in config/physical-arm.toml)
  // the plant and the controller would take both cores from the test and from whatever runs beside it. With a
  // lockstep plant both get this.
  static std::vector<std::string> normalScheduling() { return {"--realtime-mode", "off"}; }
  // With a lockstep plant the controller gets lockstepPatience() before `extra` (which may override it).
  void startPlant(bool lockstep, const std::vector<std::string>& extra = {});
  void startController(const std::vector<std::string>& extra = {});
  // One more controller beside controller(), which the test owns: two controllers at once.
  std::unique_ptr<ChildProcess> startExtraController(const std::string& log_name);
  ChildProcess& plant() { return *plant_; }
  ChildProcess& controller() { return *controller_; }
  void stopController(int sig);

  // Handles LCM until the predicate holds; false on timeout.
  bool waitFor(const std::function<bool()>& done, std::chrono::milliseconds timeout = std::chrono::seconds(60));
  // Waits until the plant has published `ticks` more states.
  bool waitTicks(int64_t ticks);

  // Sends a target, repeating it until the controller acknowledges it; returns its id. This is the operator's
  // protocol, as armctl move runs it (a target may be sent before the controller has subscribed, or into a
  // flood that fills its socket's buffer), not a test's retry: a repeat carries the same utime, and the
  // controller takes it as the same target (ControllerNode::isRepeat). The test fails right there, by an exception
  // that says which, when the bus refuses to publish the target or no status names it (taken or rejected) in 30 s.
  int64_t sendPoseTarget(double x, double y, double alpha, int8_t elbow = 0);
  int64_t sendJointTarget(const std::vector<double>& q);
  // Sends an excitation (its utime set to now) until the controller acknowledges it, as a target; returns its id.
  int64_t sendExcitation(arm::excitation_t excitation);
  bool targetSettled(int64_t id) const;  // holding it, or rejected it
  // Sends a joint target and waits until the controller holds it: false if it was rejected or never settled.
  bool reachedJointTarget(const std::vector<double>& q);
  void publishRaw(const std::string& channel, const std::vector<uint8_t>& bytes);

  const ArmListener& listener() const { return *listener_; }
  const Channels& channels() const { return channels_; }
  const std::string& url() const { return url_; }
  const std::string& dir() const { return dir_; }
  std::string diagnostics();  // the processes' logs, for failure messages

 private:
  template <class Message>
  int64_t sendUntilAcknowledged(const std::string& channel, Message& target);
  std::vector<std::string> commonArgs(const std::string& url) const;
  std::vector<std::string> controllerArgs() const;

  std::string name_;
  std::string url_;
  std::string plant_url_;
  std::string config_ = ARM_DEFAULT_CONFIG;
  std::string dir_;
  std::string channel_prefix_;
  std::vector<std::string> security_args_;  // --set lines for the processes
  Channels channels_;
  std::unique_ptr<LcmBus> bus_;
  std::unique_ptr<ArmListener> listener_;
  std::unique_ptr<ChildProcess> plant_;
  std::unique_ptr<ChildProcess> controller_;
  int controller_starts_ = 0;
  bool plant_lockstep_ = false;
};

}  // namespace arm::test
