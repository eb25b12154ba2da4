// objscan dataset ...: the catalog of a scan collection, download,
// screening, statistics, batch reconstruction (local or SLURM) and reports.
#include <pthread.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include <fmt/format.h>

#include "dataset_cli.h"
#include "subcommands.h"

namespace objscan::cli {

namespace dataset_cli {

void add_dataset_option(CLI::App& sub, std::string& dir) {
  const char* env = std::getenv("OBJSCAN_DATASET");
  dir = env && *env ? env : ".";
  sub.add_option("-d,--dataset", dir, "dataset folder holding catalog.sqlite ($OBJSCAN_DATASET, else .)")
      ->capture_default_str();
}

std::string self_binary() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("objscan") : p.string();
}

CancelOnSignal::CancelOnSignal() {
  sigemptyset(&set_);
  for (int s : {SIGINT, SIGTERM, SIGHUP, SIGUSR1}) sigaddset(&set_, s);
  pthread_sigmask(SIG_BLOCK, &set_, &old_);
  waiter_ = std::thread([this] {
    for (;;) {
      int sig = 0;
      if (sigwait(&set_, &sig) != 0 || sig == SIGUSR1) return;
      if (!cancel_.exchange(true)) {
        signal_ = sig;
        fmt::print(stderr, "\nobjscan: {} received: stopping (finished work is kept)\n", strsignal(sig));
      }
    }
  });
}

CancelOnSignal::~CancelOnSignal() {
  pthread_kill(waiter_.native_handle(), SIGUSR1);
  waiter_.join();
  pthread_sigmask(SIG_SETMASK, &old_, nullptr);
}

}  // namespace dataset_cli

void add_dataset(CLI::App& sub) {
  sub.require_subcommand(1);
  dataset_cli::add_catalog_commands(sub);
  dataset_cli::add_download_command(sub);
  dataset_cli::add_screen_command(sub);
  dataset_cli::add_batch_commands(sub);
  dataset_cli::add_site_command(sub);
}

}  // namespace objscan::cli
