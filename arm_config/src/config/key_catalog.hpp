#pragma once
// The keys the config reader accepts, as it reads them: docs/configuration.md is checked against this list,
// so a key cannot be added, renamed or dropped without the reference following.
#include <string>
#include <vector>

namespace arm {

struct RenamedKey {
  std::string old_key;  // still read, with a warning, for one release
  std::string key;      // the spelling to use
};

struct ConfigKeys {
  std::vector<std::string> accepted;  // dotted ("controller.reached.angle_tolerance_rad"), in reading order
  std::vector<RenamedKey> renamed;
};

// Every key of every section, found by running the reader over an empty file.
ConfigKeys listConfigKeys();

}  // namespace arm
