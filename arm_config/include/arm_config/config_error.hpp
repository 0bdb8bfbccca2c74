#pragma once
#include <stdexcept>

namespace arm {

// A broken config: the message names the key and the value. Processes exit with status 2.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace arm
