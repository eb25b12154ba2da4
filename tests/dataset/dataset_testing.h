// Helpers of the dataset tests: tiny synthetic Redwood scans, the objscan
// binary under test, and the standard set of batch scans (some built to fail).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace objscan::dataset::testing {

// A tiny synthetic scan: a slowly moving wavy surface about 1 m away.
struct ScanSpec {
  int frames = 12;               // frames written
  int width = 160, height = 120;  // image size (intrinsics scaled from PrimeSense)
  double fps = 30.0;             // nominal frame rate
  double valid = 1.0;            // fraction of each depth image (left part) with depth
  bool fast = false;             // depth jumps between 0.8 m and 1.6 m every frame
  int gap_after = -1;            // after this frame, skip 10 frame intervals of time
  int swap_times_at = -1;        // swap this frame's timestamp with the next one's
  int seed = 0;                  // varies the surface (different content hash)
};

// Writes the scan as a Redwood zip with io::RedwoodWriter; returns the path.
std::filesystem::path write_scan(const std::filesystem::path& zip, const ScanSpec& spec);

// The batch test set in `dir`: ok1..ok3 (reconstruct), nodepth (no valid
// depth: the test job reports tracking lost), corrupt (not a zip) and empty
// (a zip without frames) - the last two make the job exit non-zero.
struct BatchScan {
  std::string id;
  std::filesystem::path path;
  std::string category;
  std::string expected;  // success, lost or failed
};
std::vector<BatchScan> write_batch_scans(const std::filesystem::path& dir);

// $OBJSCAN_BINARY, else the objscan built with the tests; the source tree.
std::string objscan_binary();
std::filesystem::path source_dir();

// The job template running tests/dataset/test_job.sh, which appends the scan
// id to runs_log each time it runs and sleeps sleep_s before working (and
// writes fill_kb kilobytes into its folder first).
std::string test_job_command(const std::filesystem::path& runs_log, double sleep_s = 0.0, int fill_kb = 0);
// How many times test_job.sh ran for `id` (lines of runs_log equal to it).
std::size_t count_runs(const std::filesystem::path& runs_log, const std::string& id);

}  // namespace objscan::dataset::testing
