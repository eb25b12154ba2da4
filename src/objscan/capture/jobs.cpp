#include "objscan/capture/jobs.h"

#include <csignal>
#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "objscan/core/atomic_file.h"
#include "objscan/dataset/process.h"

namespace objscan::capture {

namespace fs = std::filesystem;

Job::Job(std::string label, std::vector<std::string> argv, fs::path log, fs::path report)
    : log_(std::move(log)), report_(std::move(report)) {
  progress_.label = std::move(label);
  std::error_code ec;
  fs::remove(log_, ec);
  dataset::ProcessSpec spec;
  spec.argv = std::move(argv);
  spec.log_file = log_;
  child_ = std::make_unique<dataset::Child>(spec);
}

Job::~Job() = default;  // dataset::Child kills and reaps a child still running

void Job::cancel() {
  if (progress_.running) child_->signal(SIGTERM);
}

const JobProgress& Job::poll() {
  if (!progress_.running) return progress_;
  const std::optional<dataset::ExitInfo> exit = child_->poll();
  read_log();
  if (exit) conclude(exit->exit_code, exit->signal);
  return progress_;
}

void Job::read_log() {
  std::ifstream in(log_, std::ios::binary);
  if (!in) return;
  in.seekg(static_cast<std::streamoff>(read_));
  std::string chunk((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  read_ += chunk.size();
  partial_line_ += chunk;
  std::size_t nl;
  while ((nl = partial_line_.find('\n')) != std::string::npos) {
    const std::string line = partial_line_.substr(0, nl);
    partial_line_.erase(0, nl + 1);
    if (line.starts_with("{\"progress\"")) {
      try {
        const nlohmann::json p = nlohmann::json::parse(line).at("progress");
        progress_.done = p.value("done", std::size_t{0});
        if (p.contains("total") && p["total"].is_number()) progress_.total = p["total"].get<std::size_t>();
        progress_.status = p.value("status", std::string());
      } catch (const nlohmann::json::exception&) {
      }
    } else if (!line.empty()) {
      last_line_ = line;
    }
  }
}

void Job::conclude(int exit_code, int signal) {
  progress_.running = false;
  progress_.ok = signal == 0 && exit_code == 0;
  std::string outcome = last_line_;
  if (!report_.empty()) {
    try {
      const nlohmann::json r = nlohmann::json::parse(read_file(report_));
      const nlohmann::json& f = r.at("frames");
      outcome = fmt::format("{}: {} of {} frames tracked", r.value("status", std::string("?")), f.value("tracked", 0),
                            f.value("read", 0));
    } catch (const std::exception&) {
    }
  }
  if (signal != 0)
    outcome = fmt::format("killed by signal {}", signal);
  else if (outcome.empty())
    outcome = fmt::format("exit code {}", exit_code);
  progress_.outcome = outcome;
}

std::unique_ptr<Job> start_reconstruction(const fs::path& objscan, const RecordingEntry& r) {
  const fs::path dir = r.scan.parent_path();
  const fs::path out = dir / (r.name + ".reconstruction");
  return std::make_unique<Job>(
      fmt::format("reconstruct {}", r.name),
      std::vector<std::string>{objscan.string(), "reconstruct", r.scan.string(), "-o", out.string(), "--json-progress"},
      dir / (r.name + ".reconstruction.log"), out / "report.json");
}

std::unique_ptr<Job> start_catalog_add(const fs::path& objscan, const RecordingEntry& r, const fs::path& dataset_dir) {
  std::vector<std::string> argv{objscan.string(),     "dataset", "add",         r.scan.string(), "-d",
                                dataset_dir.string(), "--mode",  r.sidecar.mode};
  if (!r.sidecar.category.empty()) {
    argv.insert(argv.end(), {"--category", r.sidecar.category, "--create-category"});
  }
  return std::make_unique<Job>(fmt::format("add {} to {}", r.name, dataset_dir.string()), std::move(argv),
                               r.scan.parent_path() / (r.name + ".catalog.log"));
}

}  // namespace objscan::capture
