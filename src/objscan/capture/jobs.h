// Background jobs of the recordings mode: `objscan reconstruct` of a
// recording (into <name>.reconstruction/, its log <name>.reconstruction.log)
// and `objscan dataset add` into a catalog, each a child process (so a
// crash or a long run never stops the app), whose progress is read from the
// lines it writes: reconstruct --json-progress prints one JSON line per
// update, {"progress": {"done": N, "total": M, "status": "tracking"}}.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "objscan/capture/recordings.h"

namespace objscan::dataset {
class Child;
}

namespace objscan::capture {

struct JobProgress {
  std::string label;  // "reconstruct scan-..."
  bool running = true;
  bool ok = false;                   // ended with exit code 0
  std::size_t done = 0;              // frames done
  std::optional<std::size_t> total;  // of frames, when known
  std::string status;                // the last status word (tracking, recovering, ...)
  std::string outcome;               // when it ended: what it says ("success: 500 of 500 frames tracked")
  double fraction() const { return total && *total > 0 ? static_cast<double>(done) / *total : 0.0; }
};

class Job {
 public:
  // Starts argv[0] (a path or a name in PATH) with stdout and stderr to `log`.
  // Throws IoError if it cannot start.
  Job(std::string label, std::vector<std::string> argv, std::filesystem::path log, std::filesystem::path report = {});
  ~Job();  // kills a job still running
  Job(const Job&) = delete;
  Job& operator=(const Job&) = delete;

  // Reads what the job wrote since the last call and whether it ended.
  const JobProgress& poll();
  void cancel();

 private:
  void read_log();
  void conclude(int exit_code, int signal);

  JobProgress progress_;
  std::filesystem::path log_, report_;
  std::uintmax_t read_ = 0;
  std::string partial_line_, last_line_;
  std::unique_ptr<dataset::Child> child_;
};

// `objscan reconstruct <scan> -o <name>.reconstruction --json-progress`.
std::unique_ptr<Job> start_reconstruction(const std::filesystem::path& objscan, const RecordingEntry& recording);
// `objscan dataset add <scan> -d <dataset> --mode M [--category C --create-category]`.
std::unique_ptr<Job> start_catalog_add(const std::filesystem::path& objscan, const RecordingEntry& recording,
                                       const std::filesystem::path& dataset_dir);

}  // namespace objscan::capture
