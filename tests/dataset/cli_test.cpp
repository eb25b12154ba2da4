// The `objscan dataset` CLI end to end: bad input gives one clear line and
// exit code 1; a small workflow from init to report works.
#include <algorithm>
#include <fstream>

#include <nlohmann/json.hpp>

#include "dataset_testing.h"
#include "objscan/dataset/process.h"
#include "testing/testing.h"

namespace objscan::dataset {
namespace {

namespace fs = std::filesystem;

Captured objscan(std::vector<std::string> args) {
  args.insert(args.begin(), testing::objscan_binary());
  return run_capture(args, 60);
}

void expect_error(const Captured& c, const std::string& what) {
  EXPECT_EQ(c.exit.exit_code, 1) << c.err;
  EXPECT_THAT(c.err, ::testing::StartsWith("objscan: error: "));
  EXPECT_THAT(c.err, ::testing::HasSubstr(what));
  EXPECT_EQ(std::count(c.err.begin(), c.err.end(), '\n'), 1) << c.err;
}

TEST(DatasetCli, BadInputIsOneClearLine) {
  const auto dir = objscan::testing::make_temp_dir("cli");
  const std::string ds = (dir / "ds").string();
  expect_error(objscan({"dataset", "stats", "-d", dir.string()}), "no catalog here");
  { std::ofstream(dir / "fake.sqlite") << "not a database, just text that is long enough to be read\n"; }
  expect_error(objscan({"dataset", "stats", "-d", (dir / "fake.sqlite").string()}), "not an objscan catalog");
  ASSERT_TRUE(objscan({"dataset", "init", ds}).exit.ok());
  expect_error(objscan({"dataset", "list", "-d", ds, "--category", "spaceship"}), "no category 'spaceship'");
  expect_error(objscan({"dataset", "add", "-d", ds, (dir / "gone.zip").string()}), "gone.zip: no such scan");

  testing::ScanSpec spec;
  const auto zip = testing::write_scan(dir / "s1.zip", spec);
  ASSERT_TRUE(objscan({"dataset", "add", "-d", ds, "--category", "mug", "--create-category", zip.string()}).exit.ok());
  expect_error(objscan({"dataset", "add", "-d", ds, "--category", "cup", zip.string()}), "no category 'cup'");
  fs::remove(zip);
  fs::remove(dir / "s1.intrinsic.json");
  expect_error(objscan({"dataset", "batch", "-d", ds, "--job-command", "true"}), "vanished");
  expect_error(objscan({"dataset", "batch", "-d", ds, "--job-command", "run {nothing}"}), "unknown placeholder");
  expect_error(objscan({"dataset", "report", "-d", ds}), "no batch run yet");
  // dataset check: a sound file whose scan vanished is reported, not an error.
  const Captured sound = objscan({"dataset", "check", "-d", ds});
  EXPECT_TRUE(sound.exit.ok()) << sound.err;
  EXPECT_THAT(sound.out, ::testing::HasSubstr("sound"));
  EXPECT_THAT(sound.out, ::testing::HasSubstr("1 of them missing"));
  EXPECT_THAT(sound.out, ::testing::HasSubstr("s1.zip is gone"));
  // The second half of the file overwritten: every command refuses it, check says why.
  const fs::path file = dir / "ds" / "catalog.sqlite";
  const auto size = fs::file_size(file);
  {
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(size / 2 / 4096 * 4096));
    const std::string junk(size - size / 2 / 4096 * 4096, '\x5a');
    f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
  }
  expect_error(objscan({"dataset", "stats", "-d", ds}), "the catalog is damaged");
  const Captured damaged = objscan({"dataset", "check", "-d", ds});
  EXPECT_EQ(damaged.exit.exit_code, 1);
  EXPECT_THAT(damaged.out, ::testing::HasSubstr("damaged: "));
  EXPECT_THAT(damaged.err, ::testing::HasSubstr("restore it from a copy"));
}

TEST(DatasetCli, InitAddBatchListReport) {
  const auto dir = objscan::testing::make_temp_dir("cli");
  const std::string ds = (dir / "ds").string();
  ASSERT_TRUE(objscan({"dataset", "init", ds}).exit.ok());
  testing::ScanSpec spec;
  spec.frames = 8;
  for (const char* id : {"a", "b"}) {
    spec.seed++;
    const auto zip = testing::write_scan(dir / (std::string(id) + ".zip"), spec);
    ASSERT_TRUE(objscan({"dataset", "add", "-d", ds, "--category", "mug", "--create-category", "--mode",
                         "handheld", zip.string()}).exit.ok());
  }
  const auto batch = objscan({"dataset", "batch", "-d", ds, "--run", "info", "--job-command",
                              "{objscan} info --json {scan}", "-j", "2"});
  ASSERT_TRUE(batch.exit.ok()) << batch.err;
  EXPECT_THAT(batch.out, ::testing::HasSubstr("2 success, 0 lost, 0 failed"));
  const auto list = objscan({"dataset", "list", "-d", ds, "--run", "info", "--status", "success"});
  EXPECT_EQ(list.out.substr(0, 2), "a\t");
  const auto csv = objscan({"dataset", "report", "-d", ds, "--format", "csv"});
  EXPECT_THAT(csv.out, ::testing::HasSubstr("mug,2,2,1.0000,0,0,0"));
  const auto stats = objscan({"dataset", "stats", "-d", ds, "--json", "--plot", (dir / "fig.svg").string()});
  const auto j = nlohmann::json::parse(stats.out);
  EXPECT_EQ(j["frames"], 16);
  EXPECT_EQ(j["mode"]["handheld"], 2);
  EXPECT_TRUE(fs::exists(dir / "fig.svg"));
  // The job's output is there, in the scan's own folder.
  EXPECT_TRUE(fs::exists(dir / "ds" / "runs" / "info" / "a" / "job.log"));
}

}  // namespace
}  // namespace objscan::dataset
