#include "arm_session.hpp"

#include "arm_config/common_options.hpp"
#include "arm_signing/message_auth.hpp"

namespace arm::armctl {
namespace {

std::optional<StopSignals> stopSignals(ArmSession::CtrlC ctrl_c) {
  if (ctrl_c == ArmSession::CtrlC::Exit) return std::nullopt;
  return std::optional<StopSignals>(std::in_place);
}

}  // namespace

ArmSession::ArmSession(const Options& options, CtrlC ctrl_c)
    : config(resolveConfig(options.common)),
      stop_signals(stopSignals(ctrl_c)),
      bus(config.lcm.url),
      authentication(authenticateBus(bus, config)),
      channels(Channels::withPrefix(config.lcm.channel_prefix)),
      listener(bus, channels) {}

}  // namespace arm::armctl
