// arm-controller: trajectory, IK and cascaded PID for the arm, driven by ARM_STATE over LCM.
#include <spdlog/spdlog.h>

#include "arm_config/process_cli.hpp"
#include "arm_loop/logging.hpp"
#include "arm_loop/realtime.hpp"
#include "arm_loop/signals.hpp"
#include "arm_signing/message_auth.hpp"
#include "controller_node.hpp"
#include "fallback_check.hpp"
#include "velocity_loop_check.hpp"

int main(int argc, char** argv) {
  CLI::App app{"arm-controller: answers each ARM_STATE with one ARM_COMMAND, moving the arm to ARM_TARGET "
               "(pose, through IK) or ARM_JOINT_TARGET (joint angles)", "arm-controller"};
  arm::CommonOptions options;
  arm::addCommonOptions(app, options);
  return arm::runProcess(app, argc, argv, [&] {
    const arm::SystemConfig config = arm::resolveConfig(options);
    arm::setupLogging("arm-controller", options.log_level);
    spdlog::info("arm-controller: law {} on model {}; {}", arm::toString(config.controller.law),
                 arm::toString(config.dynamics.model), arm::enforceStableVelocityLoops(config));
    spdlog::info("arm-controller: {}; states later than {} ticks are late for the loop_delay reflex",
                 arm::enforceStableFallback(config), arm::toleratedDelayTicks(config));
    arm::StopSignals signals;  // before LCM starts its thread
    arm::logRealtime("arm-controller", arm::applyRealtime(config.realtime.forProcess("arm-controller")));  // before LCM, whose thread inherits it
    arm::LcmBus bus(config.lcm.url);
    spdlog::info("arm-controller: {}", arm::authenticateBus(bus, config));
    arm::ControllerNode node(config, bus, arm::systemClock());
    const int status = node.run(signals.fd());
    arm::flushLogging();
    return status;
  });
}
