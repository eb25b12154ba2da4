#include "objscan/dataset/process.h"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "objscan/core/error.h"

namespace objscan::dataset {

std::string ExitInfo::describe() const {
  if (signal != 0) return fmt::format("killed by signal {} ({})", signal, strsignal(signal));
  return fmt::format("exit code {}", exit_code);
}

namespace {

ExitInfo decode_status(int status) {
  ExitInfo e;
  if (WIFEXITED(status)) e.exit_code = WEXITSTATUS(status);
  else if (WIFSIGNALED(status)) e.signal = WTERMSIG(status);
  return e;
}

std::vector<char*> c_argv(const std::vector<std::string>& argv) {
  std::vector<char*> out;
  for (const auto& a : argv) out.push_back(const_cast<char*>(a.c_str()));
  out.push_back(nullptr);
  return out;
}

struct Fds {
  int log = -1, out = -1, err = -1;
};

// What the child sets up before exec.
struct Setup {
  bool group = true, pdeath = true;
  rlim_t memory_limit = 0;  // RLIMIT_AS, 0 = none
  pid_t parent = 0;
};

// Only async-signal-safe calls between fork and exec. Reports errno on `report`.
[[noreturn]] void child_exec(char* const* argv, const Fds& fds, const Setup& setup, int report) {
  sigset_t none;
  sigemptyset(&none);
  sigprocmask(SIG_SETMASK, &none, nullptr);
  for (int s : {SIGINT, SIGTERM, SIGHUP, SIGPIPE, SIGQUIT}) ::signal(s, SIG_DFL);
  if (setup.group) setpgid(0, 0);
  if (setup.memory_limit > 0) {
    const rlimit limit{setup.memory_limit, setup.memory_limit};
    setrlimit(RLIMIT_AS, &limit);
  }
  if (setup.pdeath) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != setup.parent) _exit(127);
  }
  const int devnull = open("/dev/null", O_RDONLY);
  if (devnull >= 0) dup2(devnull, 0);
  if (fds.out >= 0) dup2(fds.out, 1);
  else if (fds.log >= 0) dup2(fds.log, 1);
  if (fds.err >= 0) dup2(fds.err, 2);
  else if (fds.log >= 0) dup2(fds.log, 2);
  execvp(argv[0], argv);
  const int err = errno;
  [[maybe_unused]] auto n = write(report, &err, sizeof err);
  _exit(127);
}

pid_t start(const std::vector<std::string>& argv, Fds fds, Setup setup) {
  if (argv.empty()) throw InvalidArgument("cannot run an empty command");
  auto cargv = c_argv(argv);
  int report[2];
  if (pipe2(report, O_CLOEXEC) != 0) throw IoError(fmt::format("pipe: {}", std::strerror(errno)));
  setup.parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    close(report[0]);
    close(report[1]);
    throw IoError(fmt::format("cannot fork to run {}: {}", argv[0], std::strerror(errno)));
  }
  if (pid == 0) child_exec(cargv.data(), fds, setup, report[1]);
  close(report[1]);
  int err = 0;
  const auto n = read(report[0], &err, sizeof err);
  close(report[0]);
  if (n == static_cast<ssize_t>(sizeof err)) {
    int status = 0;
    waitpid(pid, &status, 0);
    throw IoError(fmt::format("cannot run '{}': {}", argv[0], std::strerror(err)));
  }
  return pid;
}

}  // namespace

Child::Child(const ProcessSpec& spec) : group_(spec.own_process_group) {
  Fds fds;
  if (!spec.log_file.empty()) {
    fds.log = open(spec.log_file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fds.log < 0)
      throw_for_file<IoError>(spec.log_file.string(), "cannot open log: {}", std::strerror(errno));
  }
  try {
    pid_ = start(spec.argv, fds, {spec.own_process_group, spec.kill_with_parent, spec.memory_limit_bytes});
  } catch (...) {
    if (fds.log >= 0) close(fds.log);
    throw;
  }
  if (fds.log >= 0) close(fds.log);
}

Child::~Child() {
  if (pid_ > 0 && !exit_) {
    signal(SIGKILL);
    wait();
  }
}

std::optional<ExitInfo> Child::poll() {
  if (exit_) return exit_;
  int status = 0;
  const pid_t r = waitpid(pid_, &status, WNOHANG);
  if (r == pid_) exit_ = decode_status(status);
  return exit_;
}

ExitInfo Child::wait() {
  while (!exit_) {
    int status = 0;
    const pid_t r = waitpid(pid_, &status, 0);
    if (r == pid_) exit_ = decode_status(status);
    else if (r < 0 && errno != EINTR) exit_ = ExitInfo{};
  }
  return *exit_;
}

void Child::signal(int sig) {
  if (pid_ <= 0 || exit_) return;
  if (group_) ::kill(-pid_, sig);
  ::kill(pid_, sig);
}

namespace {

void drain(int fd, std::string& into, bool& open_flag) {
  char buf[4096];
  const ssize_t n = read(fd, buf, sizeof buf);
  if (n > 0) into.append(buf, static_cast<std::size_t>(n));
  else if (n == 0 || (errno != EINTR && errno != EAGAIN)) open_flag = false;
}

}  // namespace

Captured run_capture(const std::vector<std::string>& argv, double timeout_s) {
  int out[2], err[2];
  if (pipe2(out, O_CLOEXEC) != 0) throw IoError("pipe failed");
  if (pipe2(err, O_CLOEXEC) != 0) {
    close(out[0]);
    close(out[1]);
    throw IoError("pipe failed");
  }
  pid_t pid = -1;
  try {
    pid = start(argv, Fds{-1, out[1], err[1]}, Setup{/*group=*/false, /*pdeath=*/true});
  } catch (...) {
    for (int fd : {out[0], out[1], err[0], err[1]}) close(fd);
    throw;
  }
  close(out[1]);
  close(err[1]);
  Captured c;
  bool out_open = true, err_open = true;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  bool killed = false;
  while (out_open || err_open) {
    pollfd p[2] = {{out_open ? out[0] : -1, POLLIN, 0}, {err_open ? err[0] : -1, POLLIN, 0}};
    ::poll(p, 2, 100);
    if (p[0].revents) drain(out[0], c.out, out_open);
    if (p[1].revents) drain(err[0], c.err, err_open);
    if (timeout_s > 0 && !killed && std::chrono::steady_clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      killed = true;
    }
  }
  close(out[0]);
  close(err[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  c.exit = decode_status(status);
  return c;
}

bool program_available(const std::string& name) {
  if (name.find('/') != std::string::npos) return access(name.c_str(), X_OK) == 0;
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::string p = path;
  std::size_t start = 0;
  while (start <= p.size()) {
    const auto end = std::min(p.find(':', start), p.size());
    const std::string dir = p.substr(start, end - start);
    if (!dir.empty() && access((dir + "/" + name).c_str(), X_OK) == 0) return true;
    start = end + 1;
  }
  return false;
}

}  // namespace objscan::dataset
