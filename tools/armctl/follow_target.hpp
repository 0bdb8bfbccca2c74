#pragma once
// armctl move, move-joints and run: send a target or a program, repeated until the controller's status names it,
// then follow it. Exit 0 when reached (a program: completed), 1 when rejected, superseded, stopped or interrupted,
// 3 on timeout, 4 when a reflex stopped the arm (it is printed, with its joint, value and threshold). Ctrl-C sends a stop and waits for the arm to come to rest, unless --detach leaves it going.
#include <arm/controller_status_t.hpp>

#include <cstdint>
#include <functional>
#include <string>

#include "arm_lcm/channels.hpp"
#include "arm_lcm/lcm_bus.hpp"
#include "armctl.hpp"

namespace arm::armctl {

// The reflex a status names, in a line: "reflex collision on joint 2: -1.07 N m beyond -1 N m, reaction float".
std::string describeReflex(const arm::controller_status_t& s);

// `send` publishes the target on the arm's channels; `on_status` sees every status about the followed target, for
// progress of its own.
int follow(const Options& options, int64_t id, const std::function<void(LcmBus&, const Channels&)>& send,
           const std::function<void(const arm::controller_status_t&)>& on_status = nullptr);

}  // namespace arm::armctl
