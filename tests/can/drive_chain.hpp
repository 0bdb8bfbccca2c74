// A BridgeChain with the plant's emulated drives (ODrive's position cascade, or MIT mode's law) and its simulated arm
// on the other side of the fake bus, and a publisher of ARM_COMMAND for the test's controller: the whole physical
// path below the controller, in-process, on the test's clock.
#pragma once
#include <arm/joint_command_t.hpp>

#include <string>

#include "bridge_chain.hpp"
#include "can_plant_node.hpp"

namespace arm::test {

struct DriveChain {
  static constexpr int64_t kTickNs = 1'000'000;

  // `more_toml`: further settings, after [can]'s protocol.
  DriveChain(const std::string& protocol, const std::string& config_name, const std::string& more_toml = "")
      : chain(parseConfig("[can]\nprotocol = \"" + protocol + "\"\n" + more_toml, config_name)),
        plant_lcm("memq://"),
        plant(chain.config, CanPlantOptions{}, plant_lcm, chain.can.drives, chain.clock),
        commands(chain.lcm, chain.channels.command) {
    plant.start(chain.clock.monotonicNs());
  }

  // One millisecond: the drives and the arm, then the bridge's tick with `answer`, the test's controller.
  template <class Answer>
  void tick(Answer&& answer) {
    chain.clock.advance(kTickNs);
    const int64_t now = chain.clock.monotonicNs();
    plant.receiveFrames(now);
    plant.onTick(1, now);
    chain.bridgeStep(now, answer);
  }

  // The test's controller: ARM_COMMAND `command` answering state `state_seq`, the next seq; false if not sent.
  bool publishCommand(int64_t state_seq, const ActuatorCommand& command) {
    return commands.publish(commandMessage(++command_seq, state_seq, command));
  }

  const SystemConfig& config() const { return chain.config; }
  BridgeNode& bridge() { return chain.bridge; }
  const JointState& truth() const { return plant.arm().truth(); }

  BridgeChain<> chain;
  BridgeListener listener{chain.lcm, chain.channels};
  LcmBus plant_lcm;
  CanPlantNode plant;
  Publisher<arm::joint_command_t> commands;
  int64_t command_seq = 0;
};

}  // namespace arm::test
