#include "objscan/dataset/batch.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <exception>
#include <mutex>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "objscan/core/error.h"
#include "objscan/core/progress.h"
#include "objscan/dataset/job.h"
#include "objscan/dataset/slurm.h"
#include "objscan/dataset/util.h"

namespace objscan::dataset {

namespace fs = std::filesystem;

void BatchOptions::check() const {
  require(pipeline == "fast" || pipeline == "hifi", "unknown pipeline '{}' (expected fast or hifi)",
          pipeline);
  require(jobs >= 1 && jobs <= 1024, "--jobs must be in [1, 1024], not {}", jobs);
  require(timeout_s >= 0, "the job timeout must not be negative");
  require(memory_limit_mib == 0.0 || memory_limit_mib >= 16.0,
          "the job memory limit must be 0 (none) or at least 16 MiB, got {}", memory_limit_mib);
  require(min_free_mib >= 0.0, "the free space to keep must not be negative, got {}", min_free_mib);
  const std::string name = run_name();
  require(name.find('/') == std::string::npos && name != "." && name != "..",
          "run name '{}' must not contain '/'", name);
  JobTemplate{command()};
  if (!inspect_command.empty()) JobTemplate{inspect_command};
}

std::string BatchOptions::command() const {
  return job_command.empty() ? default_job_command(pipeline) : job_command;
}

RunLock::RunLock(const fs::path& root) {
  std::error_code ec;
  fs::create_directories(root, ec);
  const fs::path file = root / ".lock";
  fd_ = open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw_for_file<IoError>(file.string(), "cannot open lock: {}", std::strerror(errno));
  if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    close(fd_);
    fd_ = -1;
    throw_for_file<IoError>(root.string(), "another batch of this run is running (it holds {})",
                            file.string());
  }
}

RunLock::~RunLock() {
  if (fd_ >= 0) close(fd_);
}

RunRecord open_batch_run(Catalog& catalog, const BatchOptions& o) {
  o.check();
  const std::string name = o.run_name();
  const fs::path root = o.output_root.empty() ? catalog.dir() / "runs" / name
                                              : fs::absolute(o.output_root);
  RunRecord want;
  want.name = name;
  want.pipeline = o.pipeline;
  want.job_command = o.command();
  want.output_dir = root.string();
  want.version = o.version;
  want.options_json = nlohmann::json{{"pipeline", o.pipeline}, {"job_command", o.command()},
                                     {"timeout_s", o.timeout_s}, {"output_root", root.string()}}
                          .dump();
  const RunRecord run = catalog.open_run(want);
  if (run.pipeline != want.pipeline || run.job_command != want.job_command)
    throw InvalidArgument(fmt::format(
        "run '{}' was started with pipeline {} and job \"{}\"; give this one another --run name",
        name, run.pipeline, run.job_command));
  if (!o.output_root.empty() && run.output_dir != want.output_dir)
    throw InvalidArgument(fmt::format("run '{}' writes into {}, not {}", name, run.output_dir,
                                      want.output_dir));
  return run;
}

namespace {

// The selected scans with local data; errors for those without, unless skipped.
std::vector<ScanRecord> runnable(Catalog& catalog, const BatchOptions& o, BatchPlan& plan) {
  ScanFilter f;
  f.categories = o.categories;
  f.ids = o.ids;
  std::vector<ScanRecord> out, no_data;
  for (auto& s : catalog.scans(f)) {
    ++plan.selected;
    std::error_code ec;
    if (s.path && fs::exists(*s.path, ec)) out.push_back(std::move(s));
    else if (o.skip_missing) ++plan.missing;
    else if (s.path)
      throw_for_file<IoError>(*s.path, "the data of scan {} vanished (registered in {}, now missing); "
                              "restore it, re-add the scan, or pass --skip-missing",
                              s.id, catalog.file().string());
    else no_data.push_back(std::move(s));
  }
  if (!no_data.empty()) {
    std::string ids;
    for (std::size_t i = 0; i < std::min<std::size_t>(5, no_data.size()); ++i) ids += " " + no_data[i].id;
    throw InvalidArgument(fmt::format(
        "{} of the {} selected scans have no local data (e.g.{}): download them with `objscan "
        "dataset download`, add them with `objscan dataset add`, or pass --skip-missing",
        no_data.size(), plan.selected, ids));
  }
  return out;
}

bool keeps(const ResultRecord& r, const BatchOptions& o) {
  if (!is_final(r.status)) return false;
  if (r.status == Status::lost && o.retry_lost) return false;
  if (r.status == Status::rejected && o.include_rejected) return false;
  return true;
}

// A finished folder of a worker whose result the catalog lacks (killed batch).
bool ingest_finished(Catalog& catalog, const RunRecord& run, const BatchOptions& o,
                     const ScanRecord& s) {
  const fs::path dir = fs::path(run.output_dir) / s.id;
  std::error_code ec;
  if (!fs::is_regular_file(dir / kResultFile, ec)) return false;
  ResultRecord r;
  try {
    r = read_result_file(dir);
  } catch (const Error&) {
    return false;  // unreadable: run the scan again
  }
  if (r.scan_id != s.id || !keeps(r, o)) return false;
  r.run_id = run.id;
  catalog.record_result(r);
  return true;
}

}  // namespace

void check_selection(Catalog& catalog, const BatchOptions& o) {
  o.check();
  BatchPlan probe;
  runnable(catalog, o, probe);
}

BatchPlan plan_batch(Catalog& catalog, const BatchOptions& o, const RunRecord& run) {
  if (!run.slurm_jobs.empty() && slurm_jobs_active(run.slurm_jobs))
    throw InvalidArgument(fmt::format("run '{}' still has SLURM jobs queued or running ({}); wait "
                                      "for them and `objscan dataset collect` first",
                                      run.name, run.slurm_jobs));
  BatchPlan plan;
  plan.run = run;
  const auto scans = runnable(catalog, o, plan);
  plan.leftovers = remove_leftovers(run.output_dir);
  auto results = catalog.results(run.id);
  const auto screened = o.include_rejected ? std::map<std::string, ScreenRecord>{} : catalog.screening();
  for (const auto& s : scans) {
    const auto it = results.find(s.id);
    if (it != results.end() && keeps(it->second, o)) {
      ++plan.done;
      continue;
    }
    if (ingest_finished(catalog, run, o, s)) {
      ++plan.ingested;
      continue;
    }
    if (const auto sc = screened.find(s.id); sc != screened.end() && !sc->second.passed) {
      ResultRecord r;
      r.run_id = run.id;
      r.scan_id = s.id;
      r.status = Status::rejected;
      for (const auto& reason : sc->second.reasons) r.reason += (r.reason.empty() ? "" : "; ") + reason;
      r.started = r.finished = utc_now();
      catalog.record_result(r);
      ++plan.rejected;
      continue;
    }
    plan.todo.push_back(JobSpec{run.name, s.id, *s.path, s.category.value_or(""), run.pipeline, run.job_command,
                                o.objscan_binary, run.output_dir, o.timeout_s, "", o.inspect_command,
                                o.memory_limit_mib, o.min_free_mib});
  }
  return plan;
}

namespace {

std::string progress_status(const std::map<Status, std::size_t>& c) {
  auto get = [&](Status s) { const auto it = c.find(s); return it == c.end() ? 0 : it->second; };
  return fmt::format("{} success, {} lost, {} failed", get(Status::success), get(Status::lost),
                     get(Status::failed));
}

}  // namespace

BatchSummary run_local_batch(Catalog& catalog, const BatchOptions& o, const std::atomic<bool>* cancel,
                             const std::function<void(const ResultRecord&)>& on_result) {
  check_selection(catalog, o);
  const RunRecord run = open_batch_run(catalog, o);
  RunLock lock(run.output_dir);
  const BatchPlan plan = plan_batch(catalog, o, run);
  BatchSummary sum;
  sum.skipped = plan.done;
  sum.ingested = plan.ingested;
  sum.rejected = plan.rejected;
  sum.missing = plan.missing;
  const std::string tag = fmt::format("{}-{}", host_name(), getpid());
  std::atomic<std::size_t> next{0};
  std::mutex mu;
  std::size_t finished = 0;
  std::exception_ptr error;
  std::atomic<bool> failed{false};
  Progress progress("scans", plan.todo.size());
  if (!o.show_progress) progress.set_enabled(false);
  auto work = [&](std::size_t worker) {
    for (std::size_t i; (i = next.fetch_add(1)) < plan.todo.size();) {
      if ((cancel && cancel->load()) || failed.load()) break;
      try {
        auto r = run_scan_job(plan.todo[i], fmt::format("{}-{}", tag, worker), cancel);
        std::lock_guard g(mu);
        if (!r) {
          ++sum.discarded;
          continue;
        }
        r->run_id = run.id;
        catalog.record_result(*r);
        ++sum.counts[r->status];
        progress.update(++finished, progress_status(sum.counts));
        if (on_result) on_result(*r);
      } catch (...) {
        std::lock_guard g(mu);
        if (!error) error = std::current_exception();
        failed = true;
      }
    }
  };
  std::vector<std::thread> pool;
  const auto n = std::min<std::size_t>(static_cast<std::size_t>(o.jobs), plan.todo.size());
  for (std::size_t w = 0; w < n; ++w) pool.emplace_back(work, w);
  for (auto& t : pool) t.join();
  progress.finish();
  if (error) std::rethrow_exception(error);
  sum.interrupted = cancel && cancel->load();
  return sum;
}

}  // namespace objscan::dataset
