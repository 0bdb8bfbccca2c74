#pragma once
// Keys handed to a systemd unit by LoadCredential= (docs/deploying.md, "Keys"). systemd copies each credential into
// a directory only the service's user can read and names it in $CREDENTIALS_DIRECTORY; the process then finds its
// key there with no --set. The file is read as any key file is (arm_signing/key_file.hpp): systemd gives it mode 0400
// and the service's user (ramfs, systemd 252), or leaves it root's with an ACL for that user, 0440 (tmpfs, systemd
// 254 on); the key reader accepts both there, and only there.
#include <string>

#include "arm_config/config.hpp"

namespace arm {

inline constexpr const char* kKeyCredential = "arm-key";               // the key it signs and checks with
inline constexpr const char* kAcceptKeyCredential = "arm-accept-key";  // a second key, while keys are rotated

// The path of credential `name` in `credentials_directory` (the value of $CREDENTIALS_DIRECTORY; null or "" when
// there is none) if that file exists, else "".
std::string credentialFile(const char* credentials_directory, const std::string& name);

// Where the config names no security.key_file, the arm-key credential's file becomes it; then, where the config
// names no accept_key_file and there is a key, the arm-accept-key credential's file becomes that.
void useKeyCredentials(SecurityConfig& security, const char* credentials_directory);

}  // namespace arm
