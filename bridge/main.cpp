// arm-bridge: the CAN motor-driver bridge. The controller cannot tell it from arm-plant.
#include <algorithm>
#include <memory>

#include "arm_can/socketcan_bus.hpp"
#include <spdlog/spdlog.h>

#include "arm_can/make_motor_protocol.hpp"
#include "arm_config/process_cli.hpp"
#include "arm_loop/logging.hpp"
#include "arm_loop/realtime.hpp"
#include "arm_loop/signals.hpp"
#include "arm_signing/message_auth.hpp"
#include "bridge_node.hpp"

int main(int argc, char** argv) {
  CLI::App app{"arm-bridge: turns ARM_COMMAND into motor-driver CAN frames and driver feedback into ARM_STATE",
               "arm-bridge"};
  arm::CommonOptions options;
  arm::addCommonOptions(app, options);
  std::optional<std::string> interface;
  std::string can_log_path;
  bool arm_on_start = false;
  app.add_option("--can", interface, "SocketCAN interface (default: can.interface from the config, vcan0)");
  app.add_flag("--arm", arm_on_start, "Arm every axis at start (an operator's choice; without it the bridge starts "
               "disarmed, and a supervisor's restart never re-arms by itself)");
  app.add_option("--can-log", can_log_path, "Write every frame sent and received to FILE in candump -L format");
  return arm::runProcess(app, argc, argv, [&] {
    arm::SystemConfig config = arm::resolveConfig(options);
    if (interface) config.can.interface = *interface;
    arm::setupLogging("arm-bridge", options.log_level);
    arm::StopSignals signals;  // before any thread starts: they all inherit the blocked signals
    // The log's writer thread starts before the real-time settings: it must not inherit the loop's priority
    // and CPU, or a slow disk would stall the loop after all.
    std::unique_ptr<arm::can::CandumpLog> can_log;
    if (!can_log_path.empty()) can_log = std::make_unique<arm::can::CandumpLog>(can_log_path, config.can.interface);
    arm::logRealtime("arm-bridge", arm::applyRealtime(config.realtime.forProcess("arm-bridge")));  // before LCM, whose thread inherits it
    auto protocol = arm::can::makeMotorProtocol(config.can);
    std::vector<arm::can::CanFilter> filters;
    for (const int node : config.can.node_ids) {
      for (const auto& f : protocol->filters(static_cast<uint8_t>(node))) {
        // One filter per id: the kernel delivers a frame once for every filter that passes it.
        const bool known = std::any_of(filters.begin(), filters.end(),
                                       [&](const arm::can::CanFilter& g) { return g.id == f.id && g.mask == f.mask; });
        if (!known) filters.push_back(f);
      }
    }
    arm::can::SocketCanBus can(config.can.interface, filters);
    if (!can.stamped()) {
      spdlog::warn("arm-bridge: {} gives no receive stamps (SO_TIMESTAMPNS refused): each ARM_STATE is stamped with "
                   "the wake-up that read its round, late by however long the loop was", config.can.interface);
    }
    arm::LcmBus bus(config.lcm.url);
    spdlog::info("arm-bridge: {}", arm::authenticateBus(bus, config));
    arm::BridgeNode node(config, bus, can, std::move(protocol), can_log.get(), arm::systemClock());
    const int status = node.run(signals.fd(), arm_on_start);
    arm::flushLogging();
    return status;
  });
}
