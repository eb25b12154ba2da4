#include "objscan/dataset/worker.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <thread>

#include <fmt/format.h>
#include <signal.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include "objscan/core/atomic_file.h"
#include "objscan/core/error.h"
#include "objscan/dataset/job.h"
#include "objscan/dataset/process.h"
#include "objscan/dataset/util.h"

namespace objscan::dataset {

namespace fs = std::filesystem;
using nlohmann::json;

json to_json(const JobSpec& j) {
  return {{"run", j.run},
          {"scan_id", j.scan_id},
          {"scan_path", j.scan_path},
          {"category", j.category},
          {"pipeline", j.pipeline},
          {"job_command", j.job_command},
          {"objscan", j.objscan_binary},
          {"output_root", j.output_root.string()},
          {"timeout_s", j.timeout_s},
          {"submission", j.submission},
          {"inspect_command", j.inspect_command},
          {"memory_limit_mib", j.memory_limit_mib},
          {"min_free_mib", j.min_free_mib}};
}

JobSpec job_spec_from_json(const json& j, const std::string& where) {
  try {
    JobSpec s;
    s.run = j.at("run").get<std::string>();
    s.scan_id = j.at("scan_id").get<std::string>();
    s.scan_path = j.at("scan_path").get<std::string>();
    s.category = j.value("category", "");
    s.pipeline = j.at("pipeline").get<std::string>();
    s.job_command = j.at("job_command").get<std::string>();
    s.objscan_binary = j.at("objscan").get<std::string>();
    s.output_root = j.at("output_root").get<std::string>();
    s.timeout_s = j.value("timeout_s", 0.0);
    s.submission = j.value("submission", "");
    s.inspect_command = j.value("inspect_command", "");
    s.memory_limit_mib = j.value("memory_limit_mib", 0.0);
    s.min_free_mib = j.value("min_free_mib", 0.0);
    return s;
  } catch (const json::exception& e) {
    throw_for_file<FormatError>(where, "bad job description: {}", e.what());
  }
}

namespace {

// The last `bytes` of a log.
std::string log_tail(const fs::path& log, std::streamoff bytes) {
  std::ifstream in(log, std::ios::binary);
  if (!in) return {};
  in.seekg(0, std::ios::end);
  const auto size = static_cast<std::streamoff>(in.tellg());
  in.seekg(std::max<std::streamoff>(0, size - bytes));
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// What failed allocations print: C++ (objscan's own "out of memory" too), C, Python.
bool says_out_of_memory(const std::string& log) {
  for (const char* m : {"bad_alloc", "out of memory", "Cannot allocate memory", "MemoryError"})
    if (log.find(m) != std::string::npos) return true;
  return false;
}

std::string last_log_line(const fs::path& log) {
  std::string tail = log_tail(log, 4096);
  while (!tail.empty() && (tail.back() == '\n' || tail.back() == '\r' || tail.back() == ' '))
    tail.pop_back();
  const auto nl = tail.rfind('\n');
  std::string line = nl == std::string::npos ? tail : tail.substr(nl + 1);
  if (line.size() > 200) line = line.substr(0, 200) + "...";
  return line;
}

// Applies the job's report.json, if any; returns false if it has no status.
bool apply_report(const fs::path& file, ResultRecord& r) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return false;
  json j;
  try {
    j = json::parse(read_file(file));
  } catch (const json::exception& e) {
    r.status = Status::failed;
    r.reason = fmt::format("{} is not valid JSON: {}", kReportFile, e.what());
    return true;
  }
  if (j.contains("metrics") && j["metrics"].is_object()) r.metrics_json = j["metrics"].dump();
  if (!j.contains("status") || !j["status"].is_string()) return false;
  const std::string s = j["status"].get<std::string>();
  if (s != "success" && s != "lost" && s != "failed") {
    r.status = Status::failed;
    r.reason = fmt::format("{} has an unknown status '{}'", kReportFile, s);
    return true;
  }
  r.status = parse_status(s);
  if (j.contains("lost_at") && j["lost_at"].is_number_integer()) r.lost_at = j["lost_at"].get<std::int64_t>();
  if (j.contains("reason") && j["reason"].is_string()) r.reason = j["reason"].get<std::string>();
  return true;
}

// The outcome from the exit and report.json alone.
ResultRecord judge_exit(const fs::path& out_dir, int exit_code, int signal, bool timed_out, double timeout_s) {
  ResultRecord r;
  if (signal == 0) r.exit_code = exit_code;
  const bool reported = apply_report(out_dir / kReportFile, r);
  const ExitInfo e{exit_code, signal};
  if (timed_out) {
    r.status = Status::failed;
    r.reason = fmt::format("timed out after {:.0f} s", timeout_s);
  } else if (reported) {
    if (!e.ok() && r.status == Status::success) {
      r.status = Status::failed;
      r.reason = fmt::format("{} although {} says success", e.describe(), kReportFile);
    } else if (r.status != Status::success && r.reason.empty()) {
      r.reason = r.status == Status::lost ? "tracking lost" : e.describe();
    }
  } else if (e.ok()) {
    r.status = Status::success;
  } else {
    r.status = Status::failed;
    const std::string line = last_log_line(out_dir / kJobLog);
    r.reason = line.empty() ? e.describe() : e.describe() + ": " + line;
  }
  if (r.status == Status::success) r.reason.clear();
  return r;
}

}  // namespace

ResultRecord judge_job(const fs::path& out_dir, int exit_code, int signal, bool timed_out, double timeout_s,
                       double memory_limit_mib) {
  ResultRecord r = judge_exit(out_dir, exit_code, signal, timed_out, timeout_s);
  const bool oom = memory_limit_mib > 0.0 && r.status == Status::failed && !timed_out &&
                   (signal == SIGKILL || says_out_of_memory(log_tail(out_dir / kJobLog, 65536)));
  if (oom) r.reason = fmt::format("out of memory (limit {:.0f} MiB): {}", memory_limit_mib, r.reason);
  return r;
}

double free_space_mib(const fs::path& path) {
  struct statvfs st {};
  if (statvfs(path.c_str(), &st) != 0)
    throw_for_file<IoError>(path.string(), "cannot stat the file system: {}", std::strerror(errno));
  return static_cast<double>(st.f_bavail) * static_cast<double>(st.f_frsize) / (1024.0 * 1024.0);
}

namespace {

[[noreturn]] void throw_disk_full(const fs::path& root, double min_free_mib, const std::string& what) {
  throw DiskFull(
      fmt::format("{}: no space left ({:.1f} MiB free, the batch keeps {:.0f} MiB): {}; free space and rerun "
                  "the batch to go on",
                  root.string(), free_space_mib(root), min_free_mib, what));
}

// Throws DiskFull when root has less than min_free_mib (0: never).
void require_free_space(const fs::path& root, double min_free_mib, const std::string& what) {
  if (min_free_mib > 0.0 && free_space_mib(root) < min_free_mib) throw_disk_full(root, min_free_mib, what);
}

}  // namespace

void apply_inspection(const fs::path& out_dir, ResultRecord& r) {
  const fs::path file = out_dir / kInspectionFile;
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    const std::string line = last_log_line(out_dir / kInspectLog);
    r.verdict_reasons = "not inspected: no " + std::string(kInspectionFile) + (line.empty() ? "" : " (" + line + ")");
    return;
  }
  try {
    const json j = json::parse(read_file(file));
    const std::string v = j.at("verdict").get<std::string>();
    if (v != "accept" && v != "reject") throw std::runtime_error("unknown verdict '" + v + "'");
    r.verdict = v;
    r.score = j.at("score").get<double>();
    std::string reasons;
    for (const json& x : j.value("reasons", json::array()))
      reasons += (reasons.empty() ? "" : "; ") + x.get<std::string>();
    r.verdict_reasons = reasons;
  } catch (const std::exception& e) {
    r.verdict.reset();
    r.score.reset();
    r.verdict_reasons = fmt::format("not inspected: {} is malformed: {}", kInspectionFile, e.what());
  }
}

json result_to_json(const ResultRecord& r) {
  json j = {{"scan_id", r.scan_id},   {"status", std::string(to_string(r.status))},
            {"reason", r.reason},      {"metrics", json::parse(r.metrics_json)},
            {"outputs", json::parse(r.outputs_json)}, {"started", r.started},
            {"finished", r.finished},  {"seconds", r.seconds}};
  j["lost_at"] = r.lost_at ? json(*r.lost_at) : json(nullptr);
  j["exit_code"] = r.exit_code ? json(*r.exit_code) : json(nullptr);
  j["verdict"] = r.verdict ? json(*r.verdict) : json(nullptr);
  j["score"] = r.score ? json(*r.score) : json(nullptr);
  j["verdict_reasons"] = r.verdict_reasons;
  return j;
}

ResultRecord read_result_file(const fs::path& dir) {
  const fs::path file = dir / kResultFile;
  const json j = read_json_file(file);
  try {
    ResultRecord r;
    r.scan_id = j.at("scan_id").get<std::string>();
    r.status = parse_status(j.at("status").get<std::string>());
    r.reason = j.value("reason", "");
    r.metrics_json = j.value("metrics", json::object()).dump();
    r.outputs_json = j.value("outputs", json::array()).dump();
    r.started = j.value("started", "");
    r.finished = j.value("finished", "");
    r.seconds = j.value("seconds", 0.0);
    if (j.contains("lost_at") && !j["lost_at"].is_null()) r.lost_at = j["lost_at"].get<std::int64_t>();
    if (j.contains("exit_code") && !j["exit_code"].is_null()) r.exit_code = j["exit_code"].get<int>();
    if (j.contains("verdict") && !j["verdict"].is_null()) r.verdict = j["verdict"].get<std::string>();
    if (j.contains("score") && !j["score"].is_null()) r.score = j["score"].get<double>();
    r.verdict_reasons = j.value("verdict_reasons", "");
    r.output_dir = fs::absolute(dir).string();
    return r;
  } catch (const json::exception& e) {
    throw_for_file<FormatError>(file.string(), "bad result: {}", e.what());
  } catch (const InvalidArgument& e) {
    throw_for_file<FormatError>(file.string(), "bad result: {}", e.what());
  }
}

std::size_t remove_leftovers(const fs::path& root, const std::string& id) {
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return 0;
  std::size_t n = 0;
  const std::string tmp = id + ".tmp-", old = id + ".old-";
  for (const auto& e : fs::directory_iterator(root)) {
    const std::string name = e.path().filename().string();
    const bool match = id.empty() ? name.find(".tmp-") != std::string::npos ||
                                        name.find(".old-") != std::string::npos
                                  : name.rfind(tmp, 0) == 0 || name.rfind(old, 0) == 0;
    if (match && e.is_directory()) {
      fs::remove_all(e.path(), ec);
      ++n;
    }
  }
  return n;
}

namespace {

struct JobRun {
  ExitInfo exit;
  bool timed_out = false;
  bool cancelled = false;
};

// Stops a running job: SIGTERM to its group, then SIGKILL after a grace period.
void stop(Child& child) {
  child.signal(SIGTERM);
  for (int i = 0; i < 100 && !child.poll(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  child.signal(SIGKILL);
  child.wait();
}

JobRun supervise(Child& child, double timeout_s, const std::atomic<bool>* cancel) {
  const auto start = std::chrono::steady_clock::now();
  JobRun run;
  for (;;) {
    if (auto e = child.poll()) {
      run.exit = *e;
      return run;
    }
    if (cancel && cancel->load()) {
      stop(child);
      run.cancelled = true;
      return run;
    }
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (timeout_s > 0 && elapsed > timeout_s) {
      stop(child);
      run.exit = child.wait();
      run.timed_out = true;
      return run;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

json list_outputs(const fs::path& dir) {
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), dir).generic_string();
    if (rel != kResultFile) files.push_back(rel);
  }
  std::sort(files.begin(), files.end());
  return files;
}

void promote(const fs::path& tmp, const fs::path& final_dir, const std::string& tag) {
  std::error_code ec;
  const fs::path old = final_dir.string() + ".old-" + tag;
  if (fs::exists(final_dir, ec)) {
    fs::remove_all(old, ec);
    fs::rename(final_dir, old, ec);
    if (ec) throw_for_file<IoError>(final_dir.string(), "cannot move aside: {}", ec.message());
  }
  fs::rename(tmp, final_dir, ec);
  if (ec) throw_for_file<IoError>(final_dir.string(), "cannot rename the finished job's folder into place: {}", ec.message());
  fs::remove_all(old, ec);
}

// Runs the job in `tmp`; nullopt if cancelled.
std::optional<ResultRecord> execute(const JobSpec& spec, const fs::path& tmp,
                                    std::vector<std::string>& argv, const std::atomic<bool>* cancel) {
  std::error_code ec;
  if (!fs::exists(spec.scan_path, ec)) {
    ResultRecord r;
    r.reason = fmt::format("scan data not found on {}: {}", host_name(), spec.scan_path);
    return r;
  }
  argv = JobTemplate(spec.job_command)
             .expand({{"objscan", spec.objscan_binary}, {"scan", spec.scan_path},
                      {"out", tmp.string()}, {"id", spec.scan_id}, {"category", spec.category},
                      {"pipeline", spec.pipeline}, {"run", spec.run}});
  std::optional<Child> child;
  try {
    ProcessSpec ps{argv, tmp / kJobLog};
    ps.memory_limit_bytes = static_cast<std::uint64_t>(spec.memory_limit_mib * 1024.0 * 1024.0);
    child.emplace(ps);
  } catch (const IoError& e) {
    ResultRecord r;
    r.reason = e.what();
    return r;
  }
  const JobRun run = supervise(*child, spec.timeout_s, cancel);
  if (run.cancelled) return std::nullopt;
  return judge_job(tmp, run.exit.exit_code, run.exit.signal, run.timed_out, spec.timeout_s, spec.memory_limit_mib);
}

// Runs the inspection in a finished job's folder; false if cancelled.
bool inspect_job(const JobSpec& spec, const fs::path& tmp, ResultRecord& r, const std::atomic<bool>* cancel) {
  const auto argv = JobTemplate(spec.inspect_command)
                        .expand({{"objscan", spec.objscan_binary},
                                 {"scan", spec.scan_path},
                                 {"out", tmp.string()},
                                 {"id", spec.scan_id},
                                 {"category", spec.category},
                                 {"pipeline", spec.pipeline},
                                 {"run", spec.run}});
  try {
    Child child(ProcessSpec{argv, tmp / kInspectLog});
    const JobRun run = supervise(child, spec.timeout_s, cancel);
    if (run.cancelled) return false;
  } catch (const IoError& e) {
    r.verdict_reasons = fmt::format("not inspected: {}", e.what());
    return true;
  }
  apply_inspection(tmp, r);
  return true;
}

}  // namespace

void write_result_folder(const fs::path& root, const ResultRecord& r, const json& extra,
                         const std::string& tag) {
  const fs::path tmp = root / (r.scan_id + ".tmp-" + tag);
  std::error_code ec;
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp, ec);
  if (ec) throw_for_file<IoError>(tmp.string(), "cannot create: {}", ec.message());
  json j = result_to_json(r);
  j.update(extra);
  write_file_atomic(tmp / kResultFile, j.dump(2) + "\n");
  promote(tmp, root / r.scan_id, tag);
}

std::optional<ResultRecord> run_scan_job(const JobSpec& spec, const std::string& tag,
                                         const std::atomic<bool>* cancel) {
  const fs::path root = fs::absolute(spec.output_root);
  const fs::path final_dir = root / spec.scan_id;
  const fs::path tmp = root / (spec.scan_id + ".tmp-" + tag);
  std::error_code ec;
  fs::create_directories(root, ec);
  require_free_space(root, spec.min_free_mib, fmt::format("{} was not started", spec.scan_id));
  fs::remove_all(tmp, ec);
  if (!fs::create_directory(tmp, ec))
    throw_for_file<IoError>(tmp.string(), "cannot create the job's folder: {}", ec.message());
  const std::string started = utc_now();
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::string> argv;
  auto r = execute(spec, tmp, argv, cancel);
  // Inspected: every reconstruction, whole or lost (a lost one is rejected, and gets its thumbnail).
  if (r && (r->status == Status::success || r->status == Status::lost) && !spec.inspect_command.empty() &&
      !inspect_job(spec, tmp, *r, cancel))
    r.reset();
  if (!r) {
    fs::remove_all(tmp, ec);
    return std::nullopt;
  }
  if (r->status == Status::failed && spec.min_free_mib > 0.0) {
    // A job that failed on a full disk is not recorded as the scan's failure.
    const bool enospc = log_tail(tmp / kJobLog, 65536).find("No space left on device") != std::string::npos;
    if (enospc || free_space_mib(root) < spec.min_free_mib) {
      fs::remove_all(tmp, ec);
      throw_disk_full(root, spec.min_free_mib,
                      fmt::format("{} failed ({}) and was not recorded", spec.scan_id, r->reason));
    }
  }
  r->scan_id = spec.scan_id;
  r->started = started;
  r->finished = utc_now();
  r->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r->outputs_json = list_outputs(tmp).dump();
  json j = result_to_json(*r);
  j["host"] = host_name();
  j["command"] = argv;
  if (!spec.submission.empty()) j["submission"] = spec.submission;
  write_file_atomic(tmp / kResultFile, j.dump(2) + "\n");
  promote(tmp, final_dir, tag);
  r->output_dir = final_dir.string();
  return r;
}

}  // namespace objscan::dataset
