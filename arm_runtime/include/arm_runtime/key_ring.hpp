#pragma once
// The keys a process signs and checks with, and the watcher of their files ([security] key_file, accept_key_file).
// Once a second the watcher looks at the files; when they changed it reads them and hands the new keys over, and the
// loop takes them at its next seal or check without a system call, an allocation or a lock. So keys rotate under a
// running process, and the loop never touches a file.
#include <sodium/crypto_auth_hmacsha512256.h>

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

namespace arm {

using KeyState = crypto_auth_hmacsha512256_state;  // a key absorbed once, copied for each message

struct RetiredKey {
  KeyState state{};
  std::string id;        // "" for an empty slot
  int64_t until_ns = 0;  // monotonic; accepted before it. 0 until the loop takes the key set
};

// What the loop signs and checks with, handed over whole.
struct KeySet {
  KeyState key{};
  KeyState accept{};
  bool has_accept = false;
  std::string key_id;
  std::string accept_id;
  std::array<RetiredKey, 2> retired;  // keys a reload took away, still accepted for a while
  std::string error;    // why changed files could not be read (the keys before stay); "" if they could
  int64_t reloads = 0;  // times changed files were read
};

class KeyRing {
 public:
  static constexpr int64_t kCheckInterval_ns = 1'000'000'000;
  // A key that a reload takes away is still accepted this long: a deployment swapping two files by two renames may
  // be read between them, and the peers may still sign with it until their own next read.
  static constexpr int64_t kRetiredKeyGrace_ns = 3 * kCheckInterval_ns;
  enum class Watch { Thread, ByHand };  // ByHand: the caller runs checkFiles() (tests)

  // Reads the files: a missing or empty accept_key_file is no second key. Throws ConfigError.
  KeyRing(std::string key_file, std::string accept_key_file, Watch watch);
  ~KeyRing();
  KeyRing(const KeyRing&) = delete;
  KeyRing& operator=(const KeyRing&) = delete;

  const KeySet& first() const { return watched_; }  // before any watching starts: the keys the files held
  // The loop's side: swaps a newer key set into `keys` if there is one, and starts the grace of keys it retired.
  bool take(KeySet& keys, int64_t now_ns) noexcept;
  // The watcher's step: reads the files again when they changed, and hands the result over.
  void checkFiles();

 private:
  struct FileStamp {
    int64_t mtime_ns = -1;
    int64_t size = -1;
    uint64_t inode = 0;
    bool operator==(const FileStamp&) const = default;
  };
  static FileStamp stampOf(const std::string& path);
  bool load(KeySet& into, std::string& problem);
  void retire(const KeyState& state, const std::string& id);
  void watch();

  std::string key_file_;
  std::string accept_key_file_;
  FileStamp key_stamp_;
  FileStamp accept_stamp_;
  KeySet watched_;      // the watcher's: the newest keys read, and the newest error
  bool unsent_ = false;  // watched_ changed since it was last handed over
  KeySet handoff_;      // the watcher's while ready_ is false, the loop's while it is true
  std::atomic<bool> ready_{false};
  std::mutex stop_mutex_;
  std::condition_variable stop_;
  bool stopping_ = false;
  std::thread watcher_;
};

}  // namespace arm
