// Batch reconstruction of catalog scans: a named run, one job per scan
// (job.h), N at a time on this machine, each into its own output folder
// (worker.h), each result recorded in the catalog in one transaction as it
// finishes. A rerun of the same run skips what is final (success, lost,
// rejected), retries what failed, and ingests finished folders that a
// killed batch had not yet recorded.
#pragma once

#include <atomic>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "objscan/dataset/catalog.h"
#include "objscan/dataset/job.h"
#include "objscan/dataset/worker.h"

namespace objscan::dataset {

struct BatchOptions {
  std::string run;                      // run name; empty = the pipeline's name
  std::string pipeline = "fast";        // fast or hifi ({pipeline}, and the default job)
  std::string job_command;              // job template (job.h); empty = the pipeline's default
  std::vector<std::string> categories;  // scans of these categories (empty = all)
  std::vector<std::string> ids;         // and/or these ids (empty = all)
  int jobs = 1;                         // scans run at once (local pool)
  std::filesystem::path output_root;    // empty = <dataset>/runs/<run>
  std::string objscan_binary = "objscan";  // the value of {objscan}
  std::string version;                  // objscan version recorded with a new run
  double timeout_s = 0.0;               // kill a job after this long (0 = never)
  double memory_limit_mib = 0.0;        // a job's address space (JobSpec::memory_limit_mib; 0 = none)
  // Free space the output folder keeps (JobSpec::min_free_mib): below it the
  // batch stops with DiskFull and records nothing for the job that ran short.
  double min_free_mib = 200.0;
  // Run in each successful job's folder to judge the reconstruction (worker.h:
  // JobSpec::inspect_command; its verdict fills Table 1's "selected"); empty: none.
  std::string inspect_command = default_inspect_command();
  bool retry_lost = false;              // rerun scans whose result is lost
  bool include_rejected = false;        // run scans that screening rejected
  bool skip_missing = false;            // skip scans without local data instead of failing
  bool show_progress = true;            // progress line on a terminal
  // Throws InvalidArgument for a bad pipeline, job template, jobs, timeout or limit.
  void check() const;
  std::string run_name() const { return run.empty() ? pipeline : run; }
  std::string command() const;          // job_command or the pipeline's default
};

// What a batch would do: the run, and the scans still to run.
struct BatchPlan {
  RunRecord run;
  std::vector<JobSpec> todo;     // scans to run, in id order
  std::size_t selected = 0;      // scans the selection named
  std::size_t done = 0;          // already final in this run (skipped)
  std::size_t ingested = 0;      // finished folders found and recorded
  std::size_t rejected = 0;      // recorded as rejected from screening
  std::size_t missing = 0;       // skipped: no local data (with skip_missing)
  std::size_t leftovers = 0;     // temporary folders of crashed workers removed
};

// Checks the options and the selection (see plan_batch) without creating
// anything, so that a batch refused for bad input leaves no run behind.
void check_selection(Catalog& catalog, const BatchOptions& options);

// Creates the run, or opens it and checks that it was started with the same
// pipeline, job and output folder (InvalidArgument otherwise).
RunRecord open_batch_run(Catalog& catalog, const BatchOptions& options);

// With the run's RunLock held: checks the selection (an unknown category or
// id, a scan without data or whose data vanished: errors), refuses while a
// SLURM job of the run is still queued, removes leftovers, ingests finished
// folders, records screening rejections, and lists what is still to run.
BatchPlan plan_batch(Catalog& catalog, const BatchOptions& options, const RunRecord& run);

struct BatchSummary {
  std::map<Status, std::size_t> counts;  // results recorded by this call, by status
  std::size_t skipped = 0;               // already final before
  std::size_t ingested = 0, rejected = 0, missing = 0;
  std::size_t discarded = 0;             // jobs interrupted by cancel (not recorded)
  bool interrupted = false;
};

// Runs the plan on a pool of options.jobs workers. Holds a lock on the run's
// output folder (a second batch of the same run fails with IoError). When
// `cancel` is raised, running jobs are stopped and discarded, and no new
// ones start. on_result is called (one at a time) after each is recorded.
BatchSummary run_local_batch(Catalog& catalog, const BatchOptions& options,
                             const std::atomic<bool>* cancel = nullptr,
                             const std::function<void(const ResultRecord&)>& on_result = {});

// An exclusive lock on a run's output folder (flock on <root>/.lock).
class RunLock {
 public:
  // Throws IoError if another process holds it.
  explicit RunLock(const std::filesystem::path& root);
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace objscan::dataset
