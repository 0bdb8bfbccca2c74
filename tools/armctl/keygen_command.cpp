// armctl keygen FILE: a new random key for [security] key_file, written with mode 0600, never over a file.
#include <fcntl.h>
#include <sodium.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <iostream>

#include "arm_runtime/message_auth.hpp"
#include "armctl.hpp"

namespace arm::armctl {

int keygen(const Options& options) {
  const std::string& path = options.output_path;
  if (sodium_init() < 0) throw ConfigError("keygen: libsodium could not start");
  AuthKey key{};
  randombytes_buf(key.data(), key.size());
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) {
    throw ConfigError("keygen '" + path + "': " + std::strerror(errno) +
                      (errno == EEXIST ? " (a key is never overwritten: remove the old file first)" : ""));
  }
  const bool written = ::write(fd, key.data(), key.size()) == static_cast<ssize_t>(key.size()) && ::fsync(fd) == 0;
  ::close(fd);
  const std::string id = keyId(key);
  sodium_memzero(key.data(), key.size());
  if (!written) {
    ::unlink(path.c_str());
    throw ConfigError("keygen '" + path + "': could not write the key");
  }
  std::cout << "wrote key " << id << " to " << path << " (32 bytes, mode 0600). Copy it, with its mode, to every "
            << "host of this arm (scp -p), and name it in [security] key_file.\n";
  return 0;
}

}  // namespace arm::armctl
