// Child processes for batch jobs and scheduler commands (fork + execvp).
// A job runs in its own process group, with a clean signal mask, stdin from
// /dev/null and stdout + stderr appended to a log file; it is killed when
// the thread that started it dies (PR_SET_PDEATHSIG), so a kill -9 of the
// batch leaves no job running on unsupervised.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <sys/types.h>

namespace objscan::dataset {

struct ExitInfo {
  int exit_code = -1;  // the exit status, if it exited
  int signal = 0;      // the signal that ended it, else 0
  bool exited() const { return signal == 0; }
  bool ok() const { return signal == 0 && exit_code == 0; }
  std::string describe() const;  // "exit code 3", "killed by signal 9"
};

struct ProcessSpec {
  std::vector<std::string> argv;        // argv[0] is looked up in PATH
  std::filesystem::path log_file;       // stdout and stderr (appended); empty = inherit
  bool own_process_group = true;        // so terminate() reaches the whole job
  bool kill_with_parent = true;         // SIGKILL when the spawning thread dies
  // The job's address space (RLIMIT_AS), bytes; 0 = unlimited. An allocation
  // beyond it fails in the job (std::bad_alloc, MemoryError) instead of the
  // machine swapping or the kernel's OOM killer picking a process.
  std::uint64_t memory_limit_bytes = 0;
};

class Child {
 public:
  // Starts the process. Throws IoError if it cannot be started (the program
  // is not found or not executable, the log cannot be opened).
  explicit Child(const ProcessSpec& spec);
  ~Child();  // kills and reaps a child still running
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  pid_t pid() const { return pid_; }
  // The exit information if it has ended; nullopt while it runs.
  std::optional<ExitInfo> poll();
  ExitInfo wait();
  // Sends `sig` to the child's process group (or the child).
  void signal(int sig);

 private:
  pid_t pid_ = -1;
  bool group_ = true;
  std::optional<ExitInfo> exit_;
};

struct Captured {
  ExitInfo exit;
  std::string out;  // standard output
  std::string err;  // standard error
};

// Runs argv to completion, capturing stdout and stderr. Kills it after
// timeout_s (> 0) and reports signal SIGKILL. Throws IoError if it cannot start.
Captured run_capture(const std::vector<std::string>& argv, double timeout_s = 0.0);

// Whether a program is found in PATH (or is an executable path).
bool program_available(const std::string& name);

}  // namespace objscan::dataset
