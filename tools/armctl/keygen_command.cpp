// armctl keygen FILE: a new random key for [security] key_file, written with mode 0600, never over a file.
#include <iostream>

#include "arm_signing/message_auth.hpp"
#include "armctl.hpp"

namespace arm::armctl {

int keygen(const Options& options) {
  const std::string id = writeNewKeyFile(options.output_path);
  std::cout << "wrote key " << id << " to " << options.output_path << " (32 bytes, mode 0600). Copy it, with its "
            << "mode, to every host of this arm (scp -p), and name it in [security] key_file.\n";
  return 0;
}

}  // namespace arm::armctl
