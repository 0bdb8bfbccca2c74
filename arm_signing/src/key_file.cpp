#include "arm_signing/key_file.hpp"

#include <fcntl.h>
#include <sodium.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "arm_config/config.hpp"
#include "arm_loop/journal_stream.hpp"

namespace arm {
namespace {

std::string octal(mode_t mode) {
  char text[8];
  std::snprintf(text, sizeof text, "%04o", static_cast<unsigned>(mode & 07777));
  return text;
}

// A credential of systemd's LoadCredential= ($CREDENTIALS_DIRECTORY, a directory only the service can enter). Where
// its file system has ACLs (tmpfs: systemd 254 on), systemd leaves the file root's at 0400 and grants the service's
// user read by an ACL, whose mask shows in the group bits: 0440. Only on ramfs (systemd 252) is it chowned at 0400.
bool inCredentialsDirectory(const std::string& path) {
  const char* dir = std::getenv("CREDENTIALS_DIRECTORY");
  if (dir == nullptr || *dir == '\0') return false;
  const std::string prefix = std::string(dir) + "/";
  return path.compare(0, prefix.size(), prefix) == 0 && path.find('/', prefix.size()) == std::string::npos;
}

// What is wrong with a key file, and whether it is who may read it (its owner, its mode, or a folder on the way):
// under systemd such a key is handed over by LoadCredential=, not fixed on the file.
struct KeyProblem {
  std::string text;  // "" when the key was read
  bool access = false;
};

KeyProblem problemWith(const std::string& path, int fd, AuthKey& key) {
  struct stat info {};
  if (fstat(fd, &info) != 0) return {std::string("cannot stat it: ") + std::strerror(errno)};
  if (!S_ISREG(info.st_mode)) return {"not a regular file"};
  // Someone else's file is someone else's key, even at mode 0600: root reads it, and whoever owns it signs.
  if (info.st_uid != geteuid() && info.st_uid != 0) {
    return {"owned by uid " + std::to_string(info.st_uid) + ", not by this process's user (uid " +
                std::to_string(geteuid()) + ") or root",
            true};
  }
  const mode_t forbidden = info.st_uid == 0 && inCredentialsDirectory(path) ? 037 : 077;
  if ((info.st_mode & forbidden) != 0) {
    return {"mode " + octal(info.st_mode) + " lets others read or write it; it must be 0600 or narrower (chmod 600 '" +
                path + "')",
            true};
  }
  if (info.st_size != static_cast<off_t>(key.size())) {
    return {std::to_string(info.st_size) + " bytes; a key is exactly 32 bytes (armctl keygen FILE makes one)"};
  }
  if (::read(fd, key.data(), key.size()) != static_cast<ssize_t>(key.size())) return {"could not read its 32 bytes"};
  return {};
}

// A service of systemd's: its stderr is the journal stream systemd made for it (INVOCATION_ID alone is also set in
// the shells of some desktops' terminals).
bool runsAsAService() { return isJournalStream(std::getenv("JOURNAL_STREAM"), STDERR_FILENO); }

// Why open() failed. Permission denied is what a key of the wrong owner or mode, or in a folder it cannot enter,
// gives a process that is not root (a unit's DynamicUser above all): the file's owner and mode, where stat() can
// still read them, say which.
KeyProblem cannotOpen(const std::string& path, int error) {
  KeyProblem problem{std::string("cannot open it: ") + std::strerror(error), error == EACCES};
  if (!problem.access) return problem;
  const std::string uid = std::to_string(geteuid());
  struct stat info {};
  if (::stat(path.c_str(), &info) == 0) {
    problem.text += " (owned by uid " + std::to_string(info.st_uid) + " at mode " + octal(info.st_mode) +
                    ", and this process runs as uid " + uid + "); the key must be this user's, at mode 0600 (chown, "
                    "then chmod 600 '" + path + "')";
  } else {
    problem.text += " (this process, uid " + uid + ", cannot enter a folder on its path); every folder up to the key "
                    "must let uid " + uid + " in";
  }
  return problem;
}

}  // namespace

bool readKeyFile(const std::string& path, AuthKey& key, std::string& problem) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  KeyProblem found;
  if (fd < 0) {
    found = cannotOpen(path, errno);
  } else {
    found = problemWith(path, fd, key);
    ::close(fd);
  }
  if (found.text.empty()) return true;
  sodium_memzero(key.data(), key.size());
  problem = "security key file '" + path + "': " + found.text;
  // A unit's own user (DynamicUser) reads no key of root's: systemd hands it over.
  if (found.access && runsAsAService() && !inCredentialsDirectory(path)) {
    problem += "; as a systemd service, give the key through LoadCredential= instead (docs/deploying.md, \"Keys\")";
  }
  return false;
}

AuthKey readKeyFile(const std::string& path) {
  AuthKey key{};
  std::string problem;
  if (!readKeyFile(path, key, problem)) throw ConfigError(problem);
  return key;
}

std::string writeNewKeyFile(const std::string& path) {
  if (sodium_init() < 0) throw ConfigError("security: libsodium could not start");
  AuthKey key{};
  randombytes_buf(key.data(), key.size());
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) {
    throw ConfigError("key file '" + path + "': " + std::strerror(errno) +
                      (errno == EEXIST ? " (a key is never overwritten: remove the old file first)" : ""));
  }
  const bool written = ::write(fd, key.data(), key.size()) == static_cast<ssize_t>(key.size()) && ::fsync(fd) == 0;
  ::close(fd);
  const std::string id = keyId(key);
  sodium_memzero(key.data(), key.size());
  if (!written) {
    ::unlink(path.c_str());
    throw ConfigError("key file '" + path + "': could not write the key");
  }
  return id;
}

std::string keyId(const AuthKey& key) {
  std::array<uint8_t, 16> hash{};
  crypto_generichash(hash.data(), hash.size(), key.data(), key.size(), nullptr, 0);
  char text[9];
  std::snprintf(text, sizeof text, "%02x%02x%02x%02x", hash[0], hash[1], hash[2], hash[3]);
  return text;
}

}  // namespace arm
