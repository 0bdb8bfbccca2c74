#pragma once
// ARM_MOTION from armctl: the operator's stop, pause, resume and speed override, and what a waiting move sends on
// Ctrl-C.
#include <cstdint>

#include "arm_session.hpp"

namespace arm::armctl {

// Sends one motion command until the controller's status names it and prints the reply. Returns 0 when taken,
// kExitRejected when refused, kExitTimeout when nothing answered within timeout_s.
int sendMotion(ArmSession& session, int8_t action, double speed, double timeout_s);
// After a stop: waits until the controller has braked to rest and prints how it holds. A second Ctrl-C (the
// session catches it) leaves at once.
int waitUntilStopped(ArmSession& session, double timeout_s);

}  // namespace arm::armctl
