// armctl move / move-joints: send a target, follow the controller's status, and exit 0 when it is
// reached, 1 when it is rejected, superseded, stopped or interrupted, 3 on timeout. Ctrl-C stops the arm, unless
// --detach leaves it going.
#include <arm/joint_target_t.hpp>
#include <arm/motion_command_t.hpp>
#include <arm/pose_target_t.hpp>
#include <fmt/format.h>

#include <cmath>
#include <functional>
#include <iostream>

#include "arm_loop/clock.hpp"
#include "arm_math/angles.hpp"
#include "armctl.hpp"
#include "follow_target.hpp"

namespace arm::armctl {
namespace {


int8_t elbowCode(const std::string& elbow) {
  if (elbow == "up") return arm::pose_target_t::ELBOW_UP;
  if (elbow == "down") return arm::pose_target_t::ELBOW_DOWN;
  if (elbow == "nearest") return arm::pose_target_t::ELBOW_NEAREST;
  return arm::pose_target_t::ELBOW_DEFAULT;
}

}  // namespace

int move(const Options& options) {
  arm::pose_target_t target;
  target.utime = wallUtime();
  target.x = options.values[0];
  target.y = options.values[1];
  target.alpha = angleArg(options, options.values[2]);
  target.elbow = elbowCode(options.elbow);
  std::cout << fmt::format("move to x {:.4f} m, y {:.4f} m, alpha {:.3f} deg, elbow {}\n", target.x, target.y,
                           radToDeg(target.alpha), options.elbow);
  return follow(options, target.utime, [&](LcmBus& bus, const Channels& channels) {
    Publisher<arm::pose_target_t>(bus, channels.pose_target).publish(target);
  });
}

int moveJoints(const Options& options) {
  arm::joint_target_t target;
  target.utime = wallUtime();
  target.num_joints = 3;
  for (const double v : options.values) target.position.push_back(angleArg(options, v));
  std::cout << fmt::format("move joints to ({:.3f}, {:.3f}, {:.3f}) deg\n", radToDeg(target.position[0]),
                           radToDeg(target.position[1]), radToDeg(target.position[2]));
  return follow(options, target.utime, [&](LcmBus& bus, const Channels& channels) {
    Publisher<arm::joint_target_t>(bus, channels.joint_target).publish(target);
  });
}

}  // namespace arm::armctl
