#pragma once
// The key files of signed messages ([security] key_file, accept_key_file): 32 random bytes that only their owner,
// the user the process runs as (or root), may read or write.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace arm {

inline constexpr size_t kAuthKeyBytes = 32;
using AuthKey = std::array<uint8_t, kAuthKeyBytes>;

// A regular file of exactly 32 bytes, owned by this process's user or by root, of mode 0600 or narrower, not a
// symbolic link. Throws ConfigError naming the file and what is wrong.
AuthKey readKeyFile(const std::string& path);
// The same without throwing: false, with `problem` saying why.
bool readKeyFile(const std::string& path, AuthKey& key, std::string& problem);
// Writes a new random key to a file that must not exist yet, with mode 0600. Returns its id; throws ConfigError.
std::string writeNewKeyFile(const std::string& path);
// A key's name for the logs and the status: 8 hex digits of its BLAKE2b hash, which tells nothing of the key.
std::string keyId(const AuthKey& key);

}  // namespace arm
