// The rows of the catalog as C++ values: scans, runs, results, screening.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace objscan::dataset {

// How a scan was recorded (the paper's Figure 3 splits its bars by this).
enum class ScanMode { unknown, stationary, handheld };
std::string_view to_string(ScanMode m);
// Parses "stationary", "handheld" or "unknown"; throws InvalidArgument.
ScanMode parse_mode(std::string_view s);

// The outcome of one scan in one batch run.
enum class Status { success, lost, failed, rejected };
std::string_view to_string(Status s);
// Parses "success", "lost", "failed" or "rejected"; throws InvalidArgument.
Status parse_status(std::string_view s);
// True for outcomes a rerun keeps (success, lost, rejected); failed is retried.
bool is_final(Status s);

struct ScanRecord {
  std::string id;                           // scan id ("00033" for Redwood)
  std::optional<std::string> path;          // local data (zip or folder), once present
  std::optional<std::string> category;      // at most one category
  ScanMode mode = ScanMode::unknown;        // stationary / handheld / unknown
  std::optional<std::int64_t> frames;       // number of RGB-D frames, once known
  std::optional<double> duration_s;         // last minus first timestamp, seconds
  std::optional<int> width, height;         // frame size, pixels
  std::optional<std::int64_t> size_bytes;   // size of the local data on disk
  std::optional<std::string> content_hash;  // hash of the local data (duplicate check)
  bool has_rgbd = true;                     // an RGB-D sequence exists for the id
  bool has_mesh = false;                    // the dataset released a model for it
  std::string source = "local";             // "redwood" (imported) or "local" (added)
  std::string added;                        // UTC time the id was first registered
};

// One batch: a named set of options applied to a selection of scans.
struct RunRecord {
  std::int64_t id = 0;        // row id
  std::string name;           // unique name chosen by the user ("fast", "hifi-2024")
  std::string pipeline;       // "fast" or "hifi"
  std::string job_command;    // the command template run per scan
  std::string options_json;   // the batch options that produced it
  std::string version;        // objscan version that started it
  std::string started;        // UTC time of its first start
  std::string output_dir;     // folder holding one sub-folder per scan
  std::string slurm_jobs;     // comma-separated SLURM job ids, if submitted there
};

// The outcome of one scan in one run.
struct ResultRecord {
  std::string scan_id;
  std::int64_t run_id = 0;
  Status status = Status::failed;
  std::optional<std::int64_t> lost_at;  // frame at which tracking was lost
  std::string reason;                   // why it is not a success (empty if it is)
  std::string metrics_json = "{}";      // the job's metrics object
  std::string output_dir;               // the scan's output folder
  std::string outputs_json = "[]";      // files in it (relative paths)
  std::optional<int> exit_code;         // the job's exit code, if it ran
  std::string started, finished;        // UTC times
  double seconds = 0.0;                 // wall time of the job
  int attempt = 1;                      // how many times this scan was run in this run
  // The inspection of a successful reconstruction (objscan inspect's
  // inspection.json): accept or reject, its score and reasons; none when not
  // inspected (or the inspection failed: verdict_reasons says why).
  std::optional<std::string> verdict;
  std::optional<double> score;
  std::string verdict_reasons;  // "; "-separated
};

// What screening found for one scan.
struct ScreenRecord {
  std::string scan_id;
  bool passed = true;
  std::vector<std::string> reasons;    // one line per problem found
  std::string measures_json = "{}";    // the measured values
  std::string options_json = "{}";     // thresholds used
  std::string screened;                // UTC time
};

// A selection of scans; every criterion given must hold.
struct ScanFilter {
  std::vector<std::string> categories;  // in any of these (each must exist); empty = all
  std::vector<std::string> ids;         // one of these (each must exist); empty = all
  std::optional<std::string> run;       // the run `status` refers to (default: the latest)
  std::optional<std::string> status;    // success|lost|failed|rejected, or pending (no result)
  bool rgbd_only = false;               // only ids that have an RGB-D sequence
  bool local_only = false;              // only scans with local data (a path)
  // Throws InvalidArgument for an unknown status word.
  void check() const;
};

}  // namespace objscan::dataset
