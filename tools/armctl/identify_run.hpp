#pragma once
// armctl identify on the arm: moves it to an excitation's start with a joint target, plays the excitation in the
// controller, and logs every state, controller status and the excitation itself, so that the run can be
// identified again offline (--from-log). It follows the controller's status and the states' own clock, so a
// lockstep plant that runs faster or slower than real time is followed alike; the wall clock only catches an arm
// that went silent. Ctrl-C stops the arm, as with armctl move; so do a reflex and a fault, which are printed.
#include <string>

#include "arm_math/fourier_trajectory.hpp"
#include "arm_session.hpp"
#include "lcm_log_writer.hpp"

namespace arm::armctl {

// The URL with a deep receive buffer, for a recorder: a lockstep plant runs many times faster than real time, and
// the kernel drops what a descheduled reader has no room for (LCM's udpm takes recv_buf_size, up to
// net.core.rmem_max). "" is LCM's default URL. Other providers stay as they are.
inline constexpr int kRecorderReceiveBufferBytes = 4 << 20;
std::string recorderUrl(const std::string& url);

// Every state, controller status, bridge status and drive torque report the session hears from now on goes into
// `log`. A write that fails (a full
// disk) is kept in `write_error`, and playExcitation stops the arm on it: a run whose log has holes is no run.
void logArmTraffic(ArmSession& session, LcmLogWriter& log, std::string& write_error);

// Returns 0 when the excitation ran to its end and the arm holds; kExitRejected (refused, stopped, interrupted,
// a fault), kExitReflex or kExitTimeout otherwise, having said why.
int playExcitation(ArmSession& session, LcmLogWriter& log, const FourierTrajectory& trajectory,
                   const std::string& name, double silence_timeout_s, std::string& write_error);

}  // namespace arm::armctl
