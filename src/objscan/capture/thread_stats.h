// What the process costs, for `objscan record --report` and bench/record_live.sh:
// threads are named (capture, rec-encode-N, rec-monitor, tracker, ...) and
// their CPU time read from /proc, so each thread's share can be reported.
#pragma once

#include <string>
#include <vector>

namespace objscan::capture {

// Names the calling thread (at most 15 characters are kept, as Linux does).
void name_this_thread(const std::string& name);

// Names the calling thread for its life and, when destroyed at its end, adds
// the CPU time it used to the process's account of ended threads, which
// thread_cpu_times() includes (an encoder that finished its recording still
// counts).
class ThreadAccount {
 public:
  explicit ThreadAccount(const std::string& name);
  ~ThreadAccount();
  ThreadAccount(const ThreadAccount&) = delete;
  ThreadAccount& operator=(const ThreadAccount&) = delete;

 private:
  std::string name_;
};

struct ThreadCpu {
  std::string name;    // the thread's name; threads of the same name are summed
  int threads = 0;     // how many had it
  double cpu_s = 0.0;  // user + system CPU seconds
};
// The process's threads by name, from /proc/self/task/*/stat, and those
// ended under a ThreadAccount, largest first.
std::vector<ThreadCpu> thread_cpu_times();
// Resident memory of the process, MB (VmRSS of /proc/self/status); 0 if unknown.
double resident_memory_mb();

}  // namespace objscan::capture
