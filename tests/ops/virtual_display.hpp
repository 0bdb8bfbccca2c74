#pragma once
// An X server in memory (Xvfb) for tests that start a GUI tool such as lcm-spy. Xvfb picks a free
// display number itself (-displayfd, read from a pipe), so tests running at once do not collide.
#include <memory>
#include <string>

#include "arm_subprocess/child_process.hpp"

namespace arm::test {

class VirtualDisplay {
 public:
  // Starts Xvfb; throws with Xvfb's output when it does not come up.
  explicit VirtualDisplay(const std::string& dir);
  const std::string& display() const { return display_; }  // e.g. ":3"

 private:
  std::unique_ptr<ChildProcess> server_;
  std::string display_;
};

}  // namespace arm::test
