// Shared pieces of the `objscan dataset ...` subcommands (one file per group:
// dataset_catalog.cpp, dataset_download.cpp, dataset_batch.cpp,
// dataset_screen.cpp).
#pragma once

#include <signal.h>

#include <atomic>
#include <memory>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>

namespace objscan::cli::dataset_cli {

// Adds -d/--dataset DIR (default: $OBJSCAN_DATASET, else the current folder).
void add_dataset_option(CLI::App& sub, std::string& dir);

// The path of the running objscan binary (for {objscan} in job commands).
std::string self_binary();

// The groups of subcommands, each adding its own to `dataset`.
void add_catalog_commands(CLI::App& dataset);
void add_download_command(CLI::App& dataset);
void add_batch_commands(CLI::App& dataset);
void add_screen_command(CLI::App& dataset);
void add_site_command(CLI::App& dataset);

// While alive, SIGINT, SIGTERM and SIGHUP do not kill the process: they
// raise flag() (waited for by a thread of its own), so that long commands
// stop cleanly. Create it before any worker thread starts.
class CancelOnSignal {
 public:
  CancelOnSignal();
  ~CancelOnSignal();
  CancelOnSignal(const CancelOnSignal&) = delete;
  CancelOnSignal& operator=(const CancelOnSignal&) = delete;
  const std::atomic<bool>* flag() const { return &cancel_; }
  int signal() const { return signal_.load(); }

 private:
  sigset_t set_{}, old_{};
  std::atomic<bool> cancel_{false};
  std::atomic<int> signal_{0};
  std::thread waiter_;
};

}  // namespace objscan::cli::dataset_cli
