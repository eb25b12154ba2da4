#include "objscan/capture/thread_stats.h"

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include <pthread.h>
#include <unistd.h>

namespace objscan::capture {

namespace {

// CPU seconds of threads that ended under a ThreadAccount, by name: the
// process's own bookkeeping, like /proc's, so one table for all.
struct EndedThreads {
  std::mutex mutex;
  std::map<std::string, ThreadCpu> by_name;
};
EndedThreads& ended_threads() {
  static EndedThreads e;
  return e;
}

double this_thread_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace

void name_this_thread(const std::string& name) { pthread_setname_np(pthread_self(), name.substr(0, 15).c_str()); }

ThreadAccount::ThreadAccount(const std::string& name) : name_(name.substr(0, 15)) { name_this_thread(name_); }

ThreadAccount::~ThreadAccount() {
  const double cpu = this_thread_cpu_s();
  EndedThreads& e = ended_threads();
  std::lock_guard lock(e.mutex);
  ThreadCpu& t = e.by_name[name_];
  t.name = name_;
  ++t.threads;
  t.cpu_s += cpu;
}

std::vector<ThreadCpu> thread_cpu_times() {
  std::map<std::string, ThreadCpu> by_name;
  const double ticks = static_cast<double>(::sysconf(_SC_CLK_TCK));
  std::error_code ec;
  for (std::filesystem::directory_iterator it("/proc/self/task", ec), end; !ec && it != end; it.increment(ec)) {
    std::ifstream in(it->path() / "stat");
    std::string line;
    if (!std::getline(in, line)) continue;
    // pid (comm) state ... : comm may hold spaces; fields after ')' are numbered from 3.
    const std::size_t open = line.find('('), close = line.rfind(')');
    if (open == std::string::npos || close == std::string::npos) continue;
    const std::string name = line.substr(open + 1, close - open - 1);
    std::istringstream rest(line.substr(close + 2));
    std::string field;
    double utime = 0, stime = 0;
    for (int i = 3; i <= 15 && rest >> field; ++i) {
      if (i == 14) utime = std::stod(field);
      if (i == 15) stime = std::stod(field);
    }
    ThreadCpu& t = by_name[name];
    t.name = name;
    ++t.threads;
    t.cpu_s += (utime + stime) / ticks;
  }
  {
    EndedThreads& e = ended_threads();
    std::lock_guard lock(e.mutex);
    for (const auto& [name, t] : e.by_name) {
      ThreadCpu& sum = by_name[name];
      sum.name = name;
      sum.threads += t.threads;
      sum.cpu_s += t.cpu_s;
    }
  }
  std::vector<ThreadCpu> out;
  for (auto& [name, t] : by_name) out.push_back(t);
  std::sort(out.begin(), out.end(), [](const ThreadCpu& a, const ThreadCpu& b) { return a.cpu_s > b.cpu_s; });
  return out;
}

double resident_memory_mb() {
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == "VmRSS:") {
      double kb = 0;
      in >> kb;
      return kb / 1024.0;
    }
    in.ignore(1 << 20, '\n');
  }
  return 0.0;
}

}  // namespace objscan::capture
