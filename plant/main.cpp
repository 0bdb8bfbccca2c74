// arm-plant: the simulated arm, stepping the configured dynamic model under ARM_COMMAND torques,
// or, with --can, under the torques of emulated ODrive drivers on a CAN bus.
#include <spdlog/spdlog.h>

#include <optional>

#include "arm_can/socketcan_bus.hpp"
#include "arm_config/process_cli.hpp"
#include "arm_loop/logging.hpp"
#include "arm_loop/realtime.hpp"
#include "arm_loop/signals.hpp"
#include "arm_signing/message_auth.hpp"
#include "can_plant_node.hpp"
#include "plant_node.hpp"

int main(int argc, char** argv) {
  CLI::App app{"arm-plant: simulates the arm, publishing ARM_STATE at a fixed rate and applying ARM_COMMAND; "
               "with --can it emulates the arm's ODrive drivers on CAN instead",
               "arm-plant"};
  arm::CommonOptions options;
  arm::addCommonOptions(app, options);
  arm::PlantOptions plant_options;
  app.add_flag("--lockstep", plant_options.lockstep,
               "Advance one tick only when the command answering the last state has arrived "
               "(deterministic, as fast as the loop allows); with --can, one tick per round of torque frames");
  std::optional<std::string> can_interface;
  arm::CanPlantOptions can_options;
  int silence_joint = 0;
  app.add_option("--can", can_interface, "Emulate ODrive axes on this SocketCAN interface (e.g. vcan0)");
  app.add_option("--silence-joint", silence_joint, "Test aid with --can: this joint's driver (1-3) goes silent")
      ->check(CLI::Range(1, 3));
  app.add_option("--silence-after", can_options.silence_after_s, "...this many seconds after start")
      ->check(CLI::NonNegativeNumber);
  return arm::runProcess(app, argc, argv, [&] {
    arm::SystemConfig config = arm::resolveConfig(options);
    arm::setupLogging("arm-plant", options.log_level);
    arm::StopSignals signals;  // before LCM starts its thread
    arm::logRealtime("arm-plant", arm::applyRealtime(config.realtime.forProcess("arm-plant")));  // before LCM, whose thread inherits it
    arm::LcmBus bus(config.lcm.url);
    spdlog::info("arm-plant: {}", arm::authenticateBus(bus, config));
    int status = 0;
    if (can_interface) {
      config.can.interface = *can_interface;
      can_options.silence_joint = silence_joint - 1;
      can_options.lockstep = plant_options.lockstep;
      std::vector<arm::can::CanFilter> filters;
      // The frames addressed to the emulated drives: ODrive's carry the node in the id's top 6 bits, MIT's are the id.
      const bool mit = config.can.protocol == "mit";
      for (const int node : config.can.node_ids) {
        filters.push_back(mit ? arm::can::CanFilter{static_cast<uint32_t>(node), 0x7FF}
                              : arm::can::CanFilter{static_cast<uint32_t>(node) << 5, 0x7E0});
      }
      arm::can::SocketCanBus can(config.can.interface, filters);
      arm::CanPlantNode node(config, can_options, bus, can, arm::systemClock());
      status = node.run(signals.fd());
    } else {
      arm::PlantNode node(config, plant_options, bus, arm::systemClock());
      status = node.run(signals.fd());
    }
    arm::flushLogging();
    return status;
  });
}
