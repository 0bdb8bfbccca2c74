// Keys from systemd's LoadCredential=: the process finds arm-key (and arm-accept-key) in $CREDENTIALS_DIRECTORY
// where its config names no key file, and reads it as any key file, at the mode 0400 systemd gives it.
#include "arm_config/key_credentials.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "arm_config/process_cli.hpp"
#include "arm_signing/key_file.hpp"

namespace arm {
namespace {

// A temporary $CREDENTIALS_DIRECTORY, set in the environment for the test's span and removed after.
class CredentialsDirectory {
 public:
  CredentialsDirectory() {
    std::string pattern = (std::filesystem::temp_directory_path() / "arm-credentials-test.XXXXXX").string();
    dir_ = mkdtemp(pattern.data());
    setenv("CREDENTIALS_DIRECTORY", dir_.c_str(), 1);
  }
  ~CredentialsDirectory() {
    unsetenv("CREDENTIALS_DIRECTORY");
    std::filesystem::remove_all(dir_);
  }
  // A credential as systemd writes it: 32 bytes of `fill`, mode 0400, owned by this process's user.
  std::string add(const std::string& name, char fill = 'k') const {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path, std::ios::binary) << std::string(kAuthKeyBytes, fill);
    chmod(path.c_str(), 0400);
    return path;
  }
  const char* path() const { return dir_.c_str(); }

 private:
  std::string dir_;
};

// systemd 254 and later (tmpfs) leave the credential root's and grant the service's user read by an ACL, whose mask
// shows as group read: 0440. Accepted in the credentials directory only, and never with a write or other bit.
TEST(KeyCredentials, ARootCredentialReadableThroughItsAclIsAKeyThereAndOnlyThere) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root to own a root file";
  CredentialsDirectory credentials;
  const std::string key = credentials.add(kKeyCredential);
  chmod(key.c_str(), 0440);
  AuthKey read{};
  std::string problem;
  EXPECT_TRUE(readKeyFile(key, read, problem)) << problem;
  EXPECT_EQ(read[0], 'k');
  const std::string elsewhere = (std::filesystem::temp_directory_path() / "arm-key-outside-credentials").string();
  std::filesystem::copy_file(key, elsewhere, std::filesystem::copy_options::overwrite_existing);
  chmod(elsewhere.c_str(), 0440);
  EXPECT_FALSE(readKeyFile(elsewhere, read, problem));
  EXPECT_NE(problem.find("mode 0440 lets others read or write it"), std::string::npos) << problem;
  std::filesystem::remove(elsewhere);
  for (const mode_t mode : {0460, 0444, 0442}) {
    chmod(key.c_str(), mode);
    EXPECT_FALSE(readKeyFile(key, read, problem)) << std::oct << mode;
  }
}

TEST(KeyCredentials, NoDirectoryOrNoFileIsNoCredential) {
  EXPECT_EQ(credentialFile(nullptr, kKeyCredential), "");
  EXPECT_EQ(credentialFile("", kKeyCredential), "");
  CredentialsDirectory credentials;
  EXPECT_EQ(credentialFile(credentials.path(), kKeyCredential), "");
  credentials.add("some-other-credential");
  EXPECT_EQ(credentialFile(credentials.path(), kKeyCredential), "");
}

TEST(KeyCredentials, TheKeyCredentialIsTheKeyFileWhereTheConfigNamesNone) {
  CredentialsDirectory credentials;
  const std::string key = credentials.add(kKeyCredential);
  SecurityConfig security;
  useKeyCredentials(security, credentials.path());
  EXPECT_EQ(security.key_file, key);
  EXPECT_EQ(security.accept_key_file, "");
}

TEST(KeyCredentials, AKeyFileInTheConfigWins) {
  CredentialsDirectory credentials;
  credentials.add(kKeyCredential);
  credentials.add(kAcceptKeyCredential);
  SecurityConfig security;
  security.key_file = "/etc/lcm-arm/arm.key";
  security.accept_key_file = "/etc/lcm-arm/accept.key";
  useKeyCredentials(security, credentials.path());
  EXPECT_EQ(security.key_file, "/etc/lcm-arm/arm.key");
  EXPECT_EQ(security.accept_key_file, "/etc/lcm-arm/accept.key");
}

TEST(KeyCredentials, TheAcceptCredentialJoinsAKeyNeverStandsAlone) {
  CredentialsDirectory credentials;
  const std::string accept = credentials.add(kAcceptKeyCredential);
  SecurityConfig alone;
  useKeyCredentials(alone, credentials.path());
  EXPECT_EQ(alone.key_file, "");
  EXPECT_EQ(alone.accept_key_file, "");  // a second key is for rotating the first, as the config reader says

  const std::string key = credentials.add(kKeyCredential);
  SecurityConfig both;
  useKeyCredentials(both, credentials.path());
  EXPECT_EQ(both.key_file, key);
  EXPECT_EQ(both.accept_key_file, accept);
}

TEST(KeyCredentials, AProcessFindsItsKeyInTheEnvironmentWithNoSet) {
  CredentialsDirectory credentials;
  const std::string key = credentials.add(kKeyCredential, 'a');
  CommonOptions options;
  const SystemConfig config = resolveConfig(options);
  EXPECT_EQ(config.security.key_file, key);
  // Read by the one key reader, at the mode systemd gives a credential.
  AuthKey expected{};
  expected.fill('a');
  EXPECT_EQ(readKeyFile(config.security.key_file), expected);
}

TEST(KeyCredentials, ACredentialOthersCanReadIsRefusedAsAnyKeyFileIs) {
  CredentialsDirectory credentials;
  const std::string key = credentials.add(kKeyCredential);
  chmod(key.c_str(), 0444);
  CommonOptions options;
  const SystemConfig config = resolveConfig(options);
  std::string problem;
  AuthKey read{};
  EXPECT_FALSE(readKeyFile(config.security.key_file, read, problem));
  EXPECT_NE(problem.find("mode 0444"), std::string::npos) << problem;
}

}  // namespace
}  // namespace arm
