#pragma once
// armctl --arm NAME: one arm of a deployment file (tools/launch.sh's, with [arms.NAME] tables) as the options it
// stands for: the deployment's LCM URL and config, and the arm's channel prefix, key file and config. What the
// command line gives itself wins over the file.
#include <string>

#include "arm_config/common_options.hpp"

namespace arm::armctl {

// Throws ConfigError naming the file, the arm, and what is wrong (an unknown arm lists the arms there are).
void applyDeploymentArm(const std::string& deployment_path, const std::string& arm, CommonOptions& options);

}  // namespace arm::armctl
