// One scan of a batch: run the job into "<root>/<id>.tmp-<tag>/", judge its
// outcome, write result.json there, then rename the folder to "<root>/<id>/".
// A folder named <id> is therefore always complete; a crash leaves at most a
// .tmp-/.old- folder, which the next batch removes. Workers never touch the
// catalog: the local pool records each result after the rename, and
// `dataset collect` ingests the result files of SLURM tasks.
#pragma once

#include <atomic>
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "objscan/core/error.h"
#include "objscan/dataset/records.h"

namespace objscan::dataset {

inline constexpr const char* kResultFile = "result.json";  // written by the worker
inline constexpr const char* kReportFile = "report.json";  // written by the job, optional
inline constexpr const char* kJobLog = "job.log";          // the job's stdout and stderr
inline constexpr const char* kInspectionFile = "inspection.json";  // written by the inspection, optional
inline constexpr const char* kInspectLog = "inspect.log";          // the inspection's stdout and stderr

// Everything a worker needs to run one scan (also one task of a SLURM manifest).
struct JobSpec {
  std::string run;               // run name ({run})
  std::string scan_id;           // {id}
  std::string scan_path;         // {scan}
  std::string category;          // {category} (empty if none)
  std::string pipeline;          // {pipeline}
  std::string job_command;       // the template (job.h)
  std::string objscan_binary;    // {objscan}
  std::filesystem::path output_root;  // the run's output folder
  double timeout_s = 0.0;        // kill the job after this long (0 = never)
  std::string submission;        // the SLURM manifest it belongs to (written to result.json)
  // Run after a job that succeeded or lost tracking, in its folder (the same
  // placeholders): it writes <out>/inspection.json, whose verdict the result
  // records. Empty: no inspection.
  std::string inspect_command;
  // The job's address space, MiB (ProcessSpec::memory_limit_bytes); 0 = none.
  // A job that fails on an allocation is reported "failed: out of memory".
  double memory_limit_mib = 0.0;
  // Free space the output folder must keep, MiB: below it no job starts, and
  // a job that failed while it ran short is not recorded (a full disk fails
  // every job alike; it is not the scan's fault): run_scan_job throws DiskFull.
  double min_free_mib = 0.0;
};

// The output folder ran out of space (JobSpec::min_free_mib).
struct DiskFull : IoError {
  using IoError::IoError;
};

// Free space of the file system holding `path`, MiB.
double free_space_mib(const std::filesystem::path& path);

nlohmann::json to_json(const JobSpec& j);
JobSpec job_spec_from_json(const nlohmann::json& j, const std::string& where);

// Runs one scan. Returns nullopt if `cancel` was raised while the job ran
// (the job is killed, its temporary folder removed, nothing written under
// <root>/<id>). Otherwise the result, whose output_dir is <root>/<id>.
// `tag` makes the temporary folder's name unique to this worker.
std::optional<ResultRecord> run_scan_job(const JobSpec& spec, const std::string& tag,
                                         const std::atomic<bool>* cancel = nullptr);

// Reads the verdict of <out_dir>/inspection.json into r (verdict, score,
// reasons); when the file is missing or malformed, leaves the verdict empty
// and says why in verdict_reasons.
void apply_inspection(const std::filesystem::path& out_dir, ResultRecord& r);

// Judges a finished job from its exit and its optional report.json; with a
// memory limit, a job that failed on an allocation (its log says so, or the
// kernel killed it) as out of memory.
ResultRecord judge_job(const std::filesystem::path& out_dir, int exit_code, int signal, bool timed_out,
                       double timeout_s, double memory_limit_mib = 0.0);

// Reads <dir>/result.json. Throws IoError / FormatError naming the file.
ResultRecord read_result_file(const std::filesystem::path& dir);
nlohmann::json result_to_json(const ResultRecord& r);

// Writes a result that no job produced (a SLURM task that died) as the
// scan's folder <root>/<id>/result.json, atomically, with `extra` fields.
void write_result_folder(const std::filesystem::path& root, const ResultRecord& r,
                         const nlohmann::json& extra, const std::string& tag);

// Removes "<root>/<id>.tmp-*" and "<root>/<id>.old-*" leftovers of crashed
// workers (for every id when id is empty). Returns how many were removed.
std::size_t remove_leftovers(const std::filesystem::path& root, const std::string& id = {});

}  // namespace objscan::dataset
