#pragma once
// A process's scheduling as /proc shows it: the fields of /proc/PID/stat (or of one thread's
// /proc/PID/task/TID/stat), and each thread's name, policy and real-time priority.
#include <dirent.h>
#include <sys/types.h>

#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

namespace arm::test {

// The fields of a stat file, numbered from 1 as proc(5) does: rt_priority is field 40, policy field 41.
inline std::vector<std::string> statFieldsOf(const std::string& path) {
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (text.rfind(')') == std::string::npos) return {};
  std::istringstream rest(text.substr(text.rfind(')') + 2));
  std::vector<std::string> fields{"", "pid", "comm"};
  for (std::string f; rest >> f;) fields.push_back(f);
  return fields;
}

inline std::vector<std::string> statFields(pid_t pid) { return statFieldsOf("/proc/" + std::to_string(pid) + "/stat"); }

struct ThreadPolicy {
  int tid = 0;
  std::string name;  // its comm
  int policy = -1;   // 0 SCHED_OTHER, 1 SCHED_FIFO
  int priority = -1;
};

inline std::vector<ThreadPolicy> threadPolicies(pid_t pid) {
  std::vector<ThreadPolicy> threads;
  const std::string tasks = "/proc/" + std::to_string(pid) + "/task";
  DIR* dir = opendir(tasks.c_str());
  if (dir == nullptr) return threads;
  while (const dirent* entry = readdir(dir)) {
    if (entry->d_name[0] < '0' || entry->d_name[0] > '9') continue;
    const std::string task = tasks + "/" + entry->d_name;
    const std::vector<std::string> fields = statFieldsOf(task + "/stat");
    if (fields.size() <= 41) continue;  // ended meanwhile
    std::ifstream comm(task + "/comm");
    ThreadPolicy t{std::stoi(entry->d_name), "", std::stoi(fields[41]), std::stoi(fields[40])};
    std::getline(comm, t.name);
    threads.push_back(t);
  }
  closedir(dir);
  return threads;
}

}  // namespace arm::test
