#include "arm_config/key_credentials.hpp"

#include <filesystem>
#include <system_error>

namespace arm {

std::string credentialFile(const char* credentials_directory, const std::string& name) {
  if (credentials_directory == nullptr || *credentials_directory == '\0') return "";
  const std::filesystem::path file = std::filesystem::path(credentials_directory) / name;
  std::error_code error;
  // symlink_status: a link is left for readKeyFile to refuse (O_NOFOLLOW), naming the file, not passed over.
  return std::filesystem::exists(std::filesystem::symlink_status(file, error)) ? file.string() : "";
}

void useKeyCredentials(SecurityConfig& security, const char* credentials_directory) {
  if (security.key_file.empty()) security.key_file = credentialFile(credentials_directory, kKeyCredential);
  if (security.accept_key_file.empty() && !security.key_file.empty()) {
    security.accept_key_file = credentialFile(credentials_directory, kAcceptKeyCredential);
  }
}

}  // namespace arm
