#pragma once
// The keys a process signs and checks with, and the watcher of their files ([security] key_file, accept_key_file).
// Once a second the watcher reads the files; when what they hold changed it hands the new keys over through a
// triple buffer, and the loop takes the newest at its next seal or check without a system call, an allocation or a
// lock. So keys rotate under a running process, and the loop never touches a file.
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
  std::string id;            // "" for an empty slot
  uint64_t retirement = 0;   // which retirement this is: a key retired again gets a grace of its own
  int64_t until_ns = 0;      // monotonic; accepted before it. 0 until the loop takes the key set
};

// What the loop signs and checks with, handed over whole.
struct KeySet {
  KeyState key{};
  KeyState accept{};
  bool has_accept = false;
  std::string key_id;
  std::string accept_id;
  std::array<RetiredKey, 2> retired;  // keys a reload took away, still accepted for a while
  std::string error;    // why the files could not be read at the last look (the keys before stay); "" if they could
  int64_t reloads = 0;  // times the files were read with new keys in them
};

class KeyRing {
 public:
  static constexpr int64_t kCheckInterval_ns = 1'000'000'000;
  // A key that a reload takes away is still accepted this long: a deployment swapping two files by two renames may
  // be read between them, and the peers may still sign with it until their own next read.
  static constexpr int64_t kRetiredKeyGrace_ns = 3 * kCheckInterval_ns;
  enum class Watch { Thread, ByHand };  // ByHand: no thread; the caller runs checkFiles() (tests)

  // Reads the files: a missing or empty accept_key_file is no second key. Throws ConfigError.
  KeyRing(std::string key_file, std::string accept_key_file, Watch watch);
  ~KeyRing();
  KeyRing(const KeyRing&) = delete;
  KeyRing& operator=(const KeyRing&) = delete;

  const KeySet& first() const { return first_; }  // the keys the files held at construction
  // The loop's side: swaps the newest key set into `keys` if there is one, and starts the grace of what it retired.
  bool take(KeySet& keys, int64_t now_ns) noexcept;
  // The watcher's step: reads the files, and hands the keys over if they are not what it handed over last. With
  // Watch::Thread the thread runs it, and a call from outside does nothing.
  void checkFiles();

 private:
  static constexpr unsigned kFresh = 4;  // in middle_: the slot there holds a set the loop has not taken
  bool read(KeySet& into, std::string& problem);
  void watch();
  void checkFilesNow();

  std::string key_file_;
  std::string accept_key_file_;
  KeySet first_;
  KeySet watched_;  // the watcher's: the newest keys read, the newest error
  uint64_t retirements_ = 0;
  // The triple buffer: the watcher writes slots_[back_], the loop reads slots_[front_], middle_ passes one over.
  std::array<KeySet, 3> slots_;
  unsigned back_ = 0;
  unsigned front_ = 1;
  std::atomic<unsigned> middle_{2};
  std::mutex stop_mutex_;
  std::condition_variable stop_;
  bool stopping_ = false;
  std::thread watcher_;
  bool by_hand_ = false;
};

}  // namespace arm
