#include "objscan/dataset/screen.h"

#include <cstdlib>
#include <fstream>

#include "dataset_testing.h"
#include "objscan/core/error.h"
#include "objscan/dataset/facts.h"
#include "testing/testing.h"

namespace objscan::dataset {
namespace {

namespace fs = std::filesystem;
using testing::ScanSpec;
using json = nlohmann::json;

ScreenOptions small_scans() {
  ScreenOptions o;
  o.min_frames = 20;
  o.min_duration_s = 0.5;
  return o;
}

std::vector<std::string> kinds(const ScreenRecord& r) {
  std::vector<std::string> k;
  for (const auto& reason : r.reasons) k.push_back(reason_kind(reason));
  return k;
}

TEST(DatasetScreen, EachProblemIsFlaggedWithItsReason) {
  const auto dir = objscan::testing::make_temp_dir("screen");
  ScanSpec good;
  good.frames = 30;
  ScreenMeasures m;
  const auto ok = screen_scan(testing::write_scan(dir / "good.zip", good), small_scans(), &m);
  EXPECT_TRUE(ok.passed) << ::testing::PrintToString(ok.reasons);
  EXPECT_EQ(m.frames, 30u);
  EXPECT_NEAR(m.duration_s, 29.0 / 30.0, 1e-3);
  EXPECT_NEAR(m.median_interval_s, 1.0 / 30.0, 1e-4);
  EXPECT_DOUBLE_EQ(m.mean_valid_depth, 1.0);
  EXPECT_EQ(m.fast_pairs, 0u);

  ScanSpec s = good;
  s.frames = 10;
  EXPECT_THAT(kinds(screen_scan(testing::write_scan(dir / "short.zip", s), small_scans())),
              ::testing::ElementsAre("too short"));
  s = good;
  s.valid = 0.1;
  EXPECT_THAT(kinds(screen_scan(testing::write_scan(dir / "holes.zip", s), small_scans())),
              ::testing::ElementsAre("too little valid depth"));
  s = good;
  s.gap_after = 10;  // ten frame intervals missing
  const auto gap = screen_scan(testing::write_scan(dir / "gap.zip", s), small_scans(), &m);
  EXPECT_THAT(kinds(gap), ::testing::ElementsAre("dropped frames"));
  EXPECT_EQ(m.time_gap_drops, 10u);
  s = good;
  s.swap_times_at = 5;
  EXPECT_THAT(kinds(screen_scan(testing::write_scan(dir / "order.zip", s), small_scans())),
              ::testing::ElementsAre("out-of-order frames"));
  s = good;
  s.fast = true;
  const auto fast = screen_scan(testing::write_scan(dir / "fast.zip", s), small_scans(), &m);
  EXPECT_THAT(kinds(fast), ::testing::ElementsAre("too fast motion"));
  EXPECT_EQ(m.fast_pairs, m.pairs);
  const auto bad = screen_scan(dir / "missing.zip", small_scans());
  EXPECT_THAT(kinds(bad), ::testing::ElementsAre("unreadable"));
  // Thresholds are options: the short scan passes a lower bar.
  auto lenient = small_scans();
  lenient.min_frames = 5;
  lenient.min_duration_s = 0.1;
  EXPECT_TRUE(screen_scan(dir / "short.zip", lenient).passed);
}

TEST(DatasetScreen, CatalogRecordsReasonsFactsAndDuplicates) {
  const auto dir = objscan::testing::make_temp_dir("screen");
  auto c = Catalog::create(dir / "ds");
  ScanSpec good;
  good.frames = 30;
  const auto a = testing::write_scan(dir / "a.zip", good);
  fs::copy_file(a, dir / "a-copy.zip");
  ScanSpec other = good;
  other.seed = 5;
  other.frames = 10;
  testing::write_scan(dir / "b.zip", other);
  AddOptions add;
  add.read_facts = false;
  for (const char* name : {"a.zip", "a-copy.zip", "b.zip"}) add_local_scan(c, dir / name, add);
  EXPECT_FALSE(c.find_scan("a")->frames);

  const auto sum = screen_catalog(c, {}, small_scans(), 2, false);
  EXPECT_EQ(sum.screened, 3u);
  EXPECT_EQ(sum.passed, 1u);
  EXPECT_EQ(sum.flagged, 2u);
  EXPECT_EQ(sum.flags.at("duplicate"), 1u);
  EXPECT_EQ(sum.flags.at("too short"), 1u);
  const auto screened = c.screening();
  EXPECT_TRUE(screened.at("a").passed);  // the first of two equal scans is kept
  EXPECT_THAT(screened.at("a-copy").reasons, ::testing::ElementsAre("duplicate: same content as a"));
  EXPECT_EQ(c.find_scan("a")->frames, 30);  // screening filled the facts in
  EXPECT_EQ(c.find_scan("b")->width, 160);

  // Screening again with the same thresholds skips, with others re-measures.
  EXPECT_EQ(screen_catalog(c, {}, small_scans(), 1, false).skipped, 3u);
  auto lenient = small_scans();
  lenient.min_frames = 5;
  lenient.min_duration_s = 0.1;
  const auto again = screen_catalog(c, {}, lenient, 1, false);
  EXPECT_EQ(again.screened, 3u);
  EXPECT_TRUE(c.screening().at("b").passed);
  EXPECT_FALSE(c.screening().at("a-copy").passed);
}

// The public metadata has no mode for most scans: screening fills it in
// with reconstruct's detector, and keeps a mode given by hand.
TEST(DatasetScreen, FillsTheUnknownModeWithTheDetectors) {
  const auto dir = objscan::testing::make_temp_dir("screen_mode");
  const std::string bin = testing::objscan_binary();
  for (const std::string args : {"--path handheld --scene toy", "--path orbit --scene tabletop"}) {
    const std::string name = args.find("handheld") != std::string::npos ? "hand" : "orbit";
    const std::string cmd = bin + " synth " + args + " --frames 130 --width 160 --height 120 -o " +
                            (dir / (name + ".zip")).string() + " > /dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  fs::copy_file(dir / "orbit.zip", dir / "given.zip");
  auto c = Catalog::create(dir / "ds");
  AddOptions add;
  add.read_facts = false;
  for (const char* name : {"hand.zip", "orbit.zip"}) add_local_scan(c, dir / name, add);
  add.mode = ScanMode::handheld;  // said by hand (wrongly): screening keeps it
  add_local_scan(c, dir / "given.zip", add);
  screen_catalog(c, {}, small_scans(), 1, false);
  EXPECT_EQ(c.find_scan("hand")->mode, ScanMode::handheld);
  EXPECT_EQ(c.find_scan("orbit")->mode, ScanMode::stationary);
  EXPECT_EQ(c.find_scan("given")->mode, ScanMode::handheld);
  const json m = json::parse(c.screening().at("hand").measures_json);
  EXPECT_EQ(m["mode"], "handheld");
  EXPECT_GT(m["mode_static_share"].get<double>(), 0.5);
}

TEST(DatasetFacts, AddReadsTheScanLikeInfo) {
  const auto dir = objscan::testing::make_temp_dir("facts");
  auto c = Catalog::create(dir / "ds");
  ScanSpec s;
  s.frames = 15;
  testing::write_scan(dir / "00042.zip", s);
  AddOptions o;
  o.category = "mug";
  EXPECT_THROW(add_local_scan(c, dir / "00042.zip", o), InvalidArgument);  // no such category
  o.create_category = true;
  o.mode = ScanMode::handheld;
  const auto r = add_local_scan(c, dir / "00042.zip", o);
  EXPECT_EQ(r.id, "00042");
  EXPECT_EQ(r.frames, 15);
  EXPECT_EQ(r.width, 160);
  EXPECT_EQ(r.height, 120);
  EXPECT_NEAR(*r.duration_s, 14.0 / 30.0, 1e-3);
  EXPECT_EQ(r.size_bytes, static_cast<std::int64_t>(fs::file_size(dir / "00042.zip")));
  EXPECT_EQ(r.content_hash->size(), 16u);
  EXPECT_EQ(r.mode, ScanMode::handheld);
  EXPECT_EQ(r.category, "mug");
  EXPECT_THROW(add_local_scan(c, dir / "nothing.zip", {}), IoError);
  { std::ofstream(dir / "bad.zip") << "not a zip"; }
  EXPECT_THROW(add_local_scan(c, dir / "bad.zip", {}), Error);
  EXPECT_EQ(default_scan_id("/x/y/00033/"), "00033");
  EXPECT_EQ(default_scan_id("/x/y/00033.zip"), "00033");
}

}  // namespace
}  // namespace objscan::dataset
