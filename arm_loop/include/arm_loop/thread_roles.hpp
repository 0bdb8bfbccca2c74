#pragma once
// Which of a process's threads are real time. The loop's own thread (the main thread, which keeps the
// program's name so that ps, pgrep and systemd show it) and LCM's receive thread are on the loop's path: they
// run at the policy realtime.hpp sets, which LCM's thread inherits when it starts. Every other thread (the log
// writer, the CAN log writer, the key watcher) must never compete with the loop: it names itself and goes back
// to normal scheduling on every CPU at its start, whatever it inherited.
#include <set>
#include <string>

namespace arm {

inline constexpr const char* kLcmThreadName = "lcm-recv";

// Names the calling thread (at most 15 characters: the kernel's limit; longer names are cut).
void nameThisThread(const char* name);
// Names the calling thread and sets it to SCHED_OTHER, nice 0, allowed on every CPU of the process's cpuset.
void becomeHelperThread(const char* name);

// The ids of this process's threads now (/proc/self/task).
std::set<int> threadIds();
// Names the threads that were not in `before` (a library's threads started meanwhile), through /proc.
// Returns how many it named.
int nameThreadsStartedSince(const std::set<int>& before, const char* name);

}  // namespace arm
