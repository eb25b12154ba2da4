// objscan dataset batch | run-task | collect | report
#include <chrono>
#include <memory>
#include <thread>

#include <fmt/format.h>

#include "dataset_cli.h"
#include "objscan/core/atomic_file.h"
#include "objscan/core/error.h"
#include "objscan/dataset/batch.h"
#include "objscan/dataset/report.h"
#include "objscan/dataset/slurm.h"
#include "subcommands.h"
#include "version.h"

namespace objscan::cli::dataset_cli {

namespace ds = objscan::dataset;

namespace {

struct BatchArgs {
  std::string dir, out;
  ds::BatchOptions batch;
  bool slurm = false;
  ds::SlurmOptions slurm_options;
  bool quiet = false;
  bool no_inspect = false;
};

void print_plan_counts(std::size_t done, std::size_t ingested, std::size_t rejected, std::size_t missing) {
  if (done) fmt::print("{} scans already done in this run: skipped\n", done);
  if (ingested) fmt::print("{} finished scans recovered from their folders\n", ingested);
  if (rejected) fmt::print("{} scans rejected by screening (recorded, not run)\n", rejected);
  if (missing) fmt::print("{} scans without local data: skipped\n", missing);
}

void run_slurm(ds::Catalog& c, const BatchArgs& a) {
  const auto sub = ds::submit_slurm_batch(c, a.batch, a.slurm_options);
  print_plan_counts(sub.plan.done, sub.plan.ingested, sub.plan.rejected, sub.plan.missing);
  if (sub.tasks == 0) {
    fmt::print("nothing to run in run '{}'\n", a.batch.run_name());
    return;
  }
  fmt::print("wrote {} ({} tasks) and {}\n", sub.script.string(), sub.tasks, sub.manifest.string());
  if (sub.job_ids.empty()) {
    for (const auto& cmd : sub.commands) fmt::print("submit with: {}\n", fmt::join(cmd, " "));
    return;
  }
  fmt::print("submitted SLURM job {}; when it has run: objscan dataset collect --run {}{}\n",
             fmt::join(sub.job_ids, ","), a.batch.run_name(), a.dir == "." ? "" : " -d " + a.dir);
}

void run_local(ds::Catalog& c, const BatchArgs& a) {
  CancelOnSignal signals;
  const auto sum = ds::run_local_batch(c, a.batch, signals.flag(), [&](const ds::ResultRecord& r) {
    if (a.quiet) return;
    const std::string verdict = r.verdict ? fmt::format("\t{} {:.2f}", *r.verdict, r.score.value_or(0.0)) : "";
    fmt::print("{}\t{}\t{:.1f} s{}{}\n", r.scan_id, ds::to_string(r.status), r.seconds, verdict,
               r.reason.empty() ? "" : "\t" + r.reason);
    std::fflush(stdout);
  });
  print_plan_counts(sum.skipped, sum.ingested, sum.rejected, sum.missing);
  auto n = [&](ds::Status s) { const auto it = sum.counts.find(s); return it == sum.counts.end() ? 0 : it->second; };
  fmt::print("run '{}': {} success, {} lost, {} failed this time\n", a.batch.run_name(), n(ds::Status::success),
             n(ds::Status::lost), n(ds::Status::failed));
  if (sum.interrupted)
    throw ExitWith{130, fmt::format("interrupted: {} running scans discarded; rerun the same command to continue",
                                    sum.discarded)};
}

void add_batch(CLI::App& parent) {
  auto* sub = parent.add_subcommand("batch", "reconstruct the selected scans, N at a time or as a SLURM array");
  auto a = std::make_shared<BatchArgs>();
  auto& b = a->batch;
  add_dataset_option(*sub, a->dir);
  sub->add_option("--category", b.categories, "scans of this category (repeatable; default: all)");
  sub->add_option("--id", b.ids, "this scan (repeatable)");
  sub->add_option("--pipeline", b.pipeline, "fast or hifi")->capture_default_str();
  sub->add_option("--jobs,-j", b.jobs, "scans at once (local pool)")->capture_default_str();
  sub->add_option("--run", b.run, "run name (default: the pipeline's name); rerun it to resume");
  sub->add_option("--job-command", b.job_command,
                  "command per scan with {objscan} {scan} {out} {id} {category} {pipeline} {run} "
                  "(default: {objscan} reconstruct {scan} [--pipeline hifi] -o {out})");
  sub->add_option("--inspect-command", b.inspect_command,
                  "run in each successful job's folder to judge it (its inspection.json gives Table 1's "
                  "\"selected\"); same placeholders")
      ->capture_default_str();
  sub->add_flag("--no-inspect", a->no_inspect, "do not inspect the reconstructions");
  sub->add_option("--out", a->out, "output folder of the run (default: <dataset>/runs/<run>)");
  sub->add_option("--timeout", b.timeout_s, "kill a job after this many seconds (0 = never)")->capture_default_str();
  sub->add_option("--memory-limit", b.memory_limit_mib,
                  "a job's memory (address space), MiB: beyond it the job fails as out of memory (0 = none)")
      ->capture_default_str();
  sub->add_option("--min-free", b.min_free_mib,
                  "MiB the output folder keeps free: below it the batch stops, recording nothing for the job "
                  "that ran short")
      ->capture_default_str();
  sub->add_flag("--retry-lost", b.retry_lost, "also rerun scans that lost tracking");
  sub->add_flag("--include-rejected", b.include_rejected, "also run scans that screening rejected");
  sub->add_flag("--skip-missing", b.skip_missing, "skip scans without local data instead of failing");
  sub->add_flag("--quiet,-q", a->quiet, "no line per finished scan");
  auto& s = a->slurm_options;
  sub->add_flag("--slurm", a->slurm, "write an sbatch array script (one task per scan) and submit it");
  sub->add_option("--partition", s.partition, "SLURM partition");
  sub->add_option("--array-limit", s.array_limit, "SLURM: at most K tasks at once (%K)");
  sub->add_option("--time", s.time_limit, "SLURM: time limit per task (e.g. 02:00:00)");
  sub->add_option("--cpus-per-task", s.cpus_per_task, "SLURM: CPUs per task");
  sub->add_option("--mem", s.memory, "SLURM: memory per task (e.g. 8G)");
  sub->add_option("--sbatch-option", s.extra, "SLURM: a further sbatch option, e.g. --account=lab (repeatable)");
  sub->add_option("--max-array-size", s.max_array_size, "SLURM: tasks per array job (MaxArraySize - 1)")->capture_default_str();
  sub->add_flag("!--no-submit", s.submit, "SLURM: write the files but do not call sbatch");
  sub->callback([a] {
    a->batch.objscan_binary = self_binary();
    a->batch.version = kVersion;
    if (!a->out.empty()) a->batch.output_root = a->out;
    a->batch.show_progress = !a->quiet;
    if (a->no_inspect) a->batch.inspect_command.clear();
    auto c = ds::Catalog::open(a->dir);
    if (a->slurm) run_slurm(c, *a);
    else run_local(c, *a);
  });
}

void add_run_task(CLI::App& parent) {
  auto* sub = parent.add_subcommand("run-task", "run one task of a batch manifest (what each SLURM array task calls)");
  auto manifest = std::make_shared<std::string>();
  auto index = std::make_shared<std::size_t>(0);
  sub->add_option("--manifest", *manifest, "tasks.json written by `dataset batch --slurm`")->required();
  sub->add_option("--index", *index, "task index")->required();
  sub->callback([manifest, index] {
    const auto r = ds::run_slurm_task(*manifest, *index);
    fmt::print("{}\t{}\t{:.1f} s\t{}{}\n", r.scan_id, ds::to_string(r.status), r.seconds, r.reason,
               r.verdict ? "\t" + *r.verdict : std::string());
  });
}

struct CollectArgs {
  std::string dir, run;
  bool wait = false, finalize = false;
  double poll_s = 5.0, max_wait_s = 0.0;
};

void print_collect(const ds::CollectSummary& s) {
  fmt::print("collected {} new results ({} already recorded), {} pending{}{}\n", s.ingested, s.unchanged, s.pending,
             s.lost_tasks ? fmt::format(", {} tasks ended without a result (recorded failed)", s.lost_tasks) : "",
             s.jobs_active ? "; SLURM jobs still queued" : "");
}

void add_collect(CLI::App& parent) {
  auto* sub = parent.add_subcommand("collect", "record the results that SLURM tasks (or workers) left in a run's folders");
  auto a = std::make_shared<CollectArgs>();
  add_dataset_option(*sub, a->dir);
  sub->add_option("--run", a->run, "the run (default: the latest)");
  sub->add_flag("--wait", a->wait, "wait until the run's SLURM jobs have left the queue, collecting as they finish");
  sub->add_option("--poll", a->poll_s, "seconds between checks with --wait")->capture_default_str();
  sub->add_option("--max-wait", a->max_wait_s, "give up waiting after this many seconds (0 = never)")->capture_default_str();
  sub->add_flag("--finalize", a->finalize, "record tasks whose jobs ended without a result as failed");
  sub->callback([a] {
    require(a->poll_s > 0, "--poll must be positive");
    auto c = ds::Catalog::open(a->dir);
    const std::string run = c.require_run(a->run).name;
    auto s = ds::collect_results(c, run, a->finalize && !a->wait);
    const auto start = std::chrono::steady_clock::now();
    CancelOnSignal signals;
    while (a->wait && s.jobs_active && !signals.flag()->load()) {
      const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (a->max_wait_s > 0 && waited > a->max_wait_s)
        throw ExitWith{1, fmt::format("SLURM jobs of run '{}' still queued after {:.0f} s", run, waited)};
      for (double t = 0; t < a->poll_s && !signals.flag()->load(); t += 0.1)
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      s = ds::collect_results(c, run, false);
    }
    // Tasks without a result are failures once their jobs have left the queue
    // (known only for jobs objscan submitted itself, or with --finalize).
    const bool submitted = !c.require_run(run).slurm_jobs.empty();
    if (a->wait && !signals.flag()->load()) s = ds::collect_results(c, run, a->finalize || submitted);
    print_collect(s);
  });
}

struct ReportArgs {
  std::string dir, run, format = "md", out;
};

void add_report(CLI::App& parent) {
  auto* sub = parent.add_subcommand("report", "the paper's Table 1 for a run: per category, sequences, reconstructed, rate");
  auto a = std::make_shared<ReportArgs>();
  add_dataset_option(*sub, a->dir);
  sub->add_option("--run", a->run, "the run (default: the latest)");
  sub->add_option("--format", a->format, "md, csv, json or html")->capture_default_str();
  sub->add_option("-o,--output", a->out, "write to this file instead of stdout");
  sub->callback([a] {
    const auto format = ds::parse_report_format(a->format);
    auto c = ds::Catalog::open(a->dir);
    const std::string text = ds::format_report(ds::make_report(c, a->run), format);
    if (a->out.empty()) fmt::print("{}", text);
    else write_file_atomic(a->out, text);
  });
}

}  // namespace

void add_batch_commands(CLI::App& dataset) {
  add_batch(dataset);
  add_run_task(dataset);
  add_collect(dataset);
  add_report(dataset);
}

}  // namespace objscan::cli::dataset_cli
