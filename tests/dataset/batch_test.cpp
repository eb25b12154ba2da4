#include "objscan/dataset/batch.h"

#include <chrono>
#include <thread>

#include <fmt/format.h>
#include <signal.h>
#include <unistd.h>

#include "dataset_testing.h"
#include "objscan/core/atomic_file.h"
#include "objscan/core/error.h"
#include "objscan/dataset/process.h"
#include "objscan/dataset/report.h"
#include "testing/testing.h"

namespace objscan::dataset {
namespace {

namespace fs = std::filesystem;
using testing::BatchScan;

struct BatchFixture {
  fs::path dir, runs_log;
  std::optional<Catalog> catalog;
  std::vector<BatchScan> scans;

  explicit BatchFixture(const std::string& name) {
    dir = objscan::testing::make_temp_dir(name);
    runs_log = dir / "runs.log";
    catalog.emplace(Catalog::create(dir / "ds"));
    scans = testing::write_batch_scans(dir / "scans");
    for (const auto& s : scans) {
      catalog->add_category(s.category);
      ScanRecord r;
      r.id = s.id;
      r.path = s.path.string();
      r.category = s.category;
      catalog->put_scan(r);
    }
  }
  BatchOptions options(double sleep_s = 0.0) const {
    BatchOptions o;
    o.run = "test";
    o.job_command = testing::test_job_command(runs_log, sleep_s);
    o.objscan_binary = testing::objscan_binary();
    o.jobs = 2;
    o.show_progress = false;
    return o;
  }
  std::map<std::string, ResultRecord> results() {
    const auto run = catalog->find_run("test");
    return run ? catalog->results(run->id) : std::map<std::string, ResultRecord>{};
  }
  // The objscan CLI running this batch, in the background.
  std::unique_ptr<Child> start_cli(double sleep_s, int jobs) const {
    return std::make_unique<Child>(ProcessSpec{
        {testing::objscan_binary(), "dataset", "batch", "-d", (dir / "ds").string(), "--run", "test",
         "--jobs", std::to_string(jobs), "--job-command", testing::test_job_command(runs_log, sleep_s)},
        dir / "cli.log"});
  }
  void expect_all_as_built() {
    const auto res = results();
    ASSERT_EQ(res.size(), scans.size());
    for (const auto& s : scans) EXPECT_EQ(to_string(res.at(s.id).status), s.expected) << s.id;
  }
  std::size_t leftovers() const {
    std::size_t n = 0;
    for (const auto& e : fs::directory_iterator(dir / "ds" / "runs" / "test")) {
      const auto name = e.path().filename().string();
      if (name.find(".tmp-") != std::string::npos || name.find(".old-") != std::string::npos) ++n;
    }
    return n;
  }
};

TEST(DatasetBatch, LocalPoolRecordsEveryOutcomeAndRerunRetriesOnlyFailures) {
  BatchFixture f("batch");
  const auto sum = run_local_batch(*f.catalog, f.options());
  EXPECT_EQ(sum.counts.at(Status::success), 3u);
  EXPECT_EQ(sum.counts.at(Status::lost), 1u);
  EXPECT_EQ(sum.counts.at(Status::failed), 2u);
  f.expect_all_as_built();
  const auto res = f.results();
  EXPECT_EQ(res.at("nodepth").lost_at, 1);
  EXPECT_EQ(res.at("nodepth").reason, "no valid depth to track");
  EXPECT_THAT(res.at("corrupt").reason, ::testing::HasSubstr("exit code"));
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(res.at("ok1").metrics_json)["valid_fraction"].get<double>(), 1.0);
  for (const auto& s : f.scans) {
    EXPECT_TRUE(fs::exists(fs::path(res.at(s.id).output_dir) / kResultFile)) << s.id;
    EXPECT_EQ(testing::count_runs(f.runs_log, s.id), 1u) << s.id;
  }
  EXPECT_TRUE(fs::exists(fs::path(res.at("ok1").output_dir) / "info.json"));

  const auto again = run_local_batch(*f.catalog, f.options());
  EXPECT_EQ(again.skipped, 4u);  // success and lost are final
  EXPECT_EQ(again.counts.at(Status::failed), 2u);
  for (const auto& s : f.scans)
    EXPECT_EQ(testing::count_runs(f.runs_log, s.id), s.expected == "failed" ? 2u : 1u) << s.id;
  EXPECT_EQ(f.results().at("corrupt").attempt, 2);

  auto lost_too = f.options();
  lost_too.retry_lost = true;
  run_local_batch(*f.catalog, lost_too);
  EXPECT_EQ(testing::count_runs(f.runs_log, "nodepth"), 2u);
  EXPECT_EQ(f.leftovers(), 0u);
}

TEST(DatasetBatch, KillMinus9MidwayThenRerunRedoesNothingFinished) {
  BatchFixture f("batch");
  auto cli = f.start_cli(/*sleep_s=*/0.5, /*jobs=*/1);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (f.results().size() < 2 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::this_thread::sleep_for(std::chrono::milliseconds(250));  // into the next job
  cli->signal(SIGKILL);
  cli->wait();
  const auto before = f.results();
  ASSERT_GE(before.size(), 2u);
  ASSERT_LT(before.size(), f.scans.size()) << "the batch finished before it was killed";
  // Everything recorded is complete on disk.
  for (const auto& [id, r] : before) EXPECT_TRUE(fs::exists(fs::path(r.output_dir) / kResultFile)) << id;

  auto rerun = f.start_cli(0.5, 2);  // the same command: the same run
  const ExitInfo e = rerun->wait();
  EXPECT_TRUE(e.ok()) << read_file(f.dir / "cli.log");
  f.expect_all_as_built();
  for (const auto& [id, r] : before) {
    if (r.status == Status::failed) continue;
    EXPECT_EQ(testing::count_runs(f.runs_log, id), 1u) << id << " was redone";
  }
  EXPECT_EQ(f.leftovers(), 0u);
}

TEST(DatasetBatch, InterruptStopsCleanlyAndRerunCompletes) {
  BatchFixture f("batch");
  auto cli = f.start_cli(/*sleep_s=*/0.5, /*jobs=*/2);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (f.results().empty() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ::kill(cli->pid(), SIGINT);
  const ExitInfo e = cli->wait();
  EXPECT_EQ(e.exit_code, 130) << read_file(f.dir / "cli.log");
  EXPECT_THAT(read_file(f.dir / "cli.log"), ::testing::HasSubstr("interrupted"));
  const auto before = f.results();
  EXPECT_LT(before.size(), f.scans.size());
  EXPECT_EQ(f.leftovers(), 0u);  // interrupted jobs leave no folder
  for (const auto& [id, r] : before) EXPECT_TRUE(fs::exists(fs::path(r.output_dir) / kResultFile)) << id;
  EXPECT_TRUE(f.start_cli(0.5, 2)->wait().ok()) << read_file(f.dir / "cli.log");
  f.expect_all_as_built();
}

TEST(DatasetBatch, FinishedFolderOfAKilledBatchIsIngestedNotRerun) {
  BatchFixture f("batch");
  const RunRecord run = open_batch_run(*f.catalog, f.options());
  // A worker finished ok1 and renamed its folder, then the batch died before recording it.
  JobSpec spec{run.name,
               "ok1",
               f.scans[0].path.string(),
               "car",
               "fast",
               run.job_command,
               testing::objscan_binary(),
               run.output_dir,
               0.0,
               "",
               ""};
  ASSERT_EQ(run_scan_job(spec, "dead-1")->status, Status::success);
  fs::create_directories(fs::path(run.output_dir) / "ok2.tmp-deadhost-99");  // a half-written one
  RunLock lock(run.output_dir);
  const auto plan = plan_batch(*f.catalog, f.options(), run);
  EXPECT_EQ(plan.ingested, 1u);
  EXPECT_EQ(plan.leftovers, 1u);
  EXPECT_EQ(plan.todo.size(), f.scans.size() - 1);
  EXPECT_EQ(f.results().at("ok1").status, Status::success);
  EXPECT_THROW(run_local_batch(*f.catalog, f.options()), IoError);  // the run is locked
}

TEST(DatasetBatch, ScreeningRejectionsAreRecordedNotRun) {
  BatchFixture f("batch");
  ScreenRecord rej;
  rej.scan_id = "ok2";
  rej.passed = false;
  rej.reasons = {"too short: 12 frames (< 100)"};
  f.catalog->record_screening(std::span<const ScreenRecord>(&rej, 1));
  auto o = f.options();
  o.ids = {"ok1", "ok2"};
  const auto sum = run_local_batch(*f.catalog, o);
  EXPECT_EQ(sum.rejected, 1u);
  EXPECT_EQ(f.results().at("ok2").status, Status::rejected);
  EXPECT_EQ(f.results().at("ok2").reason, "too short: 12 frames (< 100)");
  EXPECT_EQ(testing::count_runs(f.runs_log, "ok2"), 0u);
  o.include_rejected = true;
  run_local_batch(*f.catalog, o);
  EXPECT_EQ(f.results().at("ok2").status, Status::success);
}

TEST(DatasetBatch, BadSelectionsAndRunsAreClearErrors) {
  BatchFixture f("batch");
  auto o = f.options();
  o.categories = {"spaceship"};
  EXPECT_THROW(run_local_batch(*f.catalog, o), InvalidArgument);
  // A scan whose data vanished.
  fs::remove(f.scans[1].path);
  o = f.options();
  try {
    run_local_batch(*f.catalog, o);
    FAIL();
  } catch (const IoError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr(f.scans[1].path.string()));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("vanished"));
  }
  o.skip_missing = true;
  o.ids = {"ok1", "ok2"};
  const auto sum = run_local_batch(*f.catalog, o);
  EXPECT_EQ(sum.missing, 1u);
  // A scan without local data.
  ScanRecord remote;
  remote.id = "00033";
  f.catalog->put_scan(remote);
  o = f.options();
  o.ids = {"00033"};
  try {
    run_local_batch(*f.catalog, o);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("no local data"));
  }
  // The same run name with another job.
  o = f.options();
  o.ids = {"ok1"};
  o.job_command = "true";
  EXPECT_THROW(run_local_batch(*f.catalog, o), InvalidArgument);
  o = f.options();
  o.pipeline = "medium";
  EXPECT_THROW(o.check(), InvalidArgument);
}

}  // namespace
}  // namespace objscan::dataset

namespace objscan::dataset {
namespace {

TEST(DatasetBatch, InspectionVerdictsAreRecordedAndFillSelected) {
  BatchFixture f("batch_inspect");
  BatchOptions o = f.options();
  o.inspect_command =
      fmt::format("sh '{}' {{out}} {{id}}", (testing::source_dir() / "tests/dataset/test_inspect.sh").string());
  run_local_batch(*f.catalog, o);
  const auto res = f.results();
  EXPECT_EQ(res.at("ok1").verdict, "accept");
  EXPECT_EQ(res.at("ok1").score, 0.8);
  EXPECT_EQ(res.at("ok2").verdict, "reject");
  EXPECT_EQ(res.at("ok2").verdict_reasons, "doubled surfaces; frames 3-9 disagree");
  EXPECT_EQ(res.at("nodepth").verdict, "reject");  // lost: inspected too (rejected)
  EXPECT_FALSE(res.at("corrupt").verdict);         // failed: nothing to inspect
  // The verdict travels in result.json (SLURM's collect reads it back).
  const ResultRecord back = read_result_file(res.at("ok2").output_dir);
  EXPECT_EQ(back.verdict, "reject");
  EXPECT_EQ(back.score, 0.3);
  // Table 1: two of the three reconstructed scans selected.
  const RunReport report = make_report(*f.catalog, "test");
  EXPECT_EQ(report.total.reconstructed, 3);
  EXPECT_EQ(report.total.selected, 2);
  EXPECT_EQ(report.total.inspected, 4);
  EXPECT_THAT(format_report(report, ReportFormat::md), ::testing::HasSubstr("| 2 | 33.3% |"));
}

TEST(DatasetBatch, MissingOrMalformedInspectionLeavesNoVerdictAndSaysWhy) {
  ResultRecord r;
  const fs::path dir = objscan::testing::make_temp_dir("inspection_file");
  apply_inspection(dir, r);
  EXPECT_FALSE(r.verdict);
  EXPECT_THAT(r.verdict_reasons, ::testing::HasSubstr("no inspection.json"));
  write_file_atomic(dir / kInspectionFile, "{\"verdict\": \"maybe\", \"score\": 1}");
  apply_inspection(dir, r);
  EXPECT_FALSE(r.verdict);
  EXPECT_THAT(r.verdict_reasons, ::testing::HasSubstr("unknown verdict 'maybe'"));
  write_file_atomic(dir / kInspectionFile, "{\"verdict\": \"accept\", \"score\": 0.7, \"reasons\": []}");
  apply_inspection(dir, r);
  EXPECT_EQ(r.verdict, "accept");
  EXPECT_EQ(r.score, 0.7);
}

// ---- faults (issue 24): memory, disk, a second batch ----

TEST(DatasetBatchFaults, AJobOverItsMemoryLimitFailsAsOutOfMemory) {
  BatchFixture f("batch_memory");
  auto o = f.options();
  o.inspect_command.clear();
  o.ids = {"ok1"};
  o.job_command = "python3 -c 'bytearray(1 << 30)'";  // 1 GiB
  o.memory_limit_mib = 256;
  run_local_batch(*f.catalog, o);
  const ResultRecord r = f.results().at("ok1");
  EXPECT_EQ(r.status, Status::failed);
  EXPECT_THAT(r.reason, ::testing::StartsWith("out of memory (limit 256 MiB)"));
  EXPECT_THAT(r.reason, ::testing::HasSubstr("MemoryError"));
  // The same job without the limit: the allocation holds (the limit, not the job, failed it).
  o.memory_limit_mib = 0;
  run_local_batch(*f.catalog, o);
  EXPECT_EQ(f.results().at("ok1").status, Status::success);
  // Killed by the kernel (SIGKILL) under a limit: out of memory; without one: just killed.
  const fs::path dir = objscan::testing::make_temp_dir("judge_oom");
  EXPECT_THAT(judge_job(dir, -1, SIGKILL, false, 0, 512).reason, ::testing::StartsWith("out of memory"));
  EXPECT_THAT(judge_job(dir, -1, SIGKILL, false, 0, 0).reason, ::testing::StartsWith("killed by signal 9"));
  o.memory_limit_mib = 4;
  EXPECT_THROW(o.check(), InvalidArgument);
}

TEST(DatasetBatchFaults, NoJobStartsWhileTheOutputFolderIsShortOfSpace) {
  BatchFixture f("batch_space");
  auto o = f.options();
  o.inspect_command.clear();
  o.min_free_mib = 1e12;  // more than any disk has
  try {
    run_local_batch(*f.catalog, o);
    FAIL() << "the batch ran without space";
  } catch (const DiskFull& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("no space left"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("was not started"));
  }
  EXPECT_TRUE(f.results().empty());
  EXPECT_FALSE(fs::exists(f.runs_log));  // no job ran
  o.min_free_mib = 1;
  run_local_batch(*f.catalog, o);
  f.expect_all_as_built();
}

TEST(DatasetBatchFaults, AFullDiskStopsTheBatchAndRecordsNothingForTheJobThatRanShort) {
  // A real full disk: a 3 MiB tmpfs as the run's output folder, mounted in a
  // private mount namespace (as root, or in a user namespace) for the batch alone.
  BatchFixture f("batch_full");
  const fs::path out = f.dir / "full";
  fs::create_directories(out);
  std::vector<std::string> argv{"unshare", "-m"};
  if (geteuid() != 0) argv.insert(argv.begin() + 1, "-r");
  for (const std::string& a : std::vector<std::string>{"sh",
                                                       "-c",
                                                       "mount -t tmpfs -o size=3m tmpfs \"$0\" || exit 77; exec \"$@\"",
                                                       out.string(),
                                                       testing::objscan_binary(),
                                                       "dataset",
                                                       "batch",
                                                       "-d",
                                                       (f.dir / "ds").string(),
                                                       "--run",
                                                       "test",
                                                       "--out",
                                                       out.string(),
                                                       "--id",
                                                       "ok1",
                                                       "--id",
                                                       "ok2",
                                                       "--id",
                                                       "ok3",
                                                       "--jobs",
                                                       "1",
                                                       "--min-free",
                                                       "1",
                                                       "--no-inspect",
                                                       "--job-command",
                                                       testing::test_job_command(f.runs_log, 0.0, /*fill_kb=*/1600)})
    argv.push_back(a);
  const Captured c = run_capture(argv, 120);
  if (c.exit.exit_code == 77 || c.err.rfind("unshare", 0) == 0) GTEST_SKIP() << "no private tmpfs here: " << c.err;
  // ok1 fits (1.6 of 3 MiB); ok2 runs out of space while it writes: the batch stops.
  EXPECT_EQ(c.exit.exit_code, 1) << c.err;
  EXPECT_THAT(c.err, ::testing::HasSubstr("no space left"));
  EXPECT_THAT(c.err, ::testing::HasSubstr("ok2 failed"));
  EXPECT_THAT(c.err, ::testing::HasSubstr("was not recorded"));
  const auto res = f.results();
  ASSERT_EQ(res.size(), 1u);
  EXPECT_EQ(res.at("ok1").status, Status::success);
  EXPECT_EQ(testing::count_runs(f.runs_log, "ok2"), 1u);
  EXPECT_EQ(testing::count_runs(f.runs_log, "ok3"), 0u);
}

TEST(DatasetBatchFaults, ASecondBatchOfTheSameRunIsRefusedAnotherRunGoesAlongside) {
  BatchFixture f("batch_two");
  auto first = f.start_cli(/*sleep_s=*/0.5, /*jobs=*/1);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(f.runs_log) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(fs::exists(f.runs_log)) << read_file(f.dir / "cli.log");  // the first holds the run
  auto batch = [&](const std::string& run) {                            // the job of start_cli
    return run_capture({testing::objscan_binary(), "dataset", "batch", "-d", (f.dir / "ds").string(), "--run", run,
                        "--jobs", "2", "--job-command", testing::test_job_command(f.runs_log, 0.5)},
                       120);
  };
  const Captured same = batch("test");
  EXPECT_EQ(same.exit.exit_code, 1);
  EXPECT_THAT(same.err, ::testing::HasSubstr("another batch of this run is running"));
  // Another run of the same catalog writes its results beside the first's.
  const Captured other = batch("other");
  EXPECT_TRUE(other.exit.ok()) << other.err;
  EXPECT_TRUE(first->wait().ok()) << read_file(f.dir / "cli.log");
  f.expect_all_as_built();
  const auto res = f.catalog->results(f.catalog->find_run("other")->id);
  ASSERT_EQ(res.size(), f.scans.size());
  for (const auto& s : f.scans) EXPECT_EQ(to_string(res.at(s.id).status), s.expected) << s.id;
}

}  // namespace
}  // namespace objscan::dataset
