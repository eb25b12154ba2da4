#include "objscan/capture/recordings.h"

#include <thread>

#include "capture_testing.h"
#include "objscan/capture/jobs.h"
#include "objscan/capture/recorder.h"
#include "objscan/core/error.h"
#include "objscan/dataset/catalog.h"

namespace objscan::capture {
namespace {

namespace fs = std::filesystem;

// A finished recording of `frames` synthetic frames named `name` in dir.
void record(const fs::path& dir, const std::string& name, int frames) {
  DeviceInfo d;
  d.spec = "synth:tabletop";
  d.camera = PinholeCamera::primesense();
  RecorderOptions o;
  o.folder = dir;
  o.name = name;
  o.min_free_bytes = 1 << 20;
  Recorder rec(d, o);
  for (int i = 1; i <= frames; ++i) {
    while (!rec.queue_has_room()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    CapturedFrame f = testing::synth_frame(i - 1);  // 12 distinct frames of the orbit at most
    f.number = i;
    rec.push(f);
  }
  rec.stop();
  rec.wait();
}

TEST(Recordings, TheListSaysWhatTheSidecarsSay) {
  const fs::path dir = testing::make_temp_dir("recordings");
  record(dir, "first", 3);
  record(dir, "second", 5);
  RecordingStore store(dir);
  const auto list = store.list();
  ASSERT_EQ(list.size(), 2u);
  const RecordingEntry& e = list[0].name == "second" ? list[0] : list[1];
  EXPECT_EQ(e.sidecar.frames, 5);
  EXPECT_NEAR(e.sidecar.duration_s(), 5 / 30.0, 1e-3);
  EXPECT_GT(e.size_bytes, 5u * 20000);
  EXPECT_FALSE(e.date.empty());
  const ImageRgb8 thumb = store.thumbnail(e, 64);
  EXPECT_EQ(thumb.width(), 64);
  EXPECT_EQ(thumb.height(), 48);
}

TEST(Recordings, MarkModeAndCategoryGoToTheSidecar) {
  const fs::path dir = testing::make_temp_dir("recordings");
  record(dir, "scan", 2);
  RecordingStore store(dir);
  store.set_mark("scan", "good");
  store.set_mode("scan", "handheld");
  store.set_category("scan", "mug");
  const RecordingSidecar s = read_sidecar(dir / "scan.recording.json");
  EXPECT_EQ(s.mark, "good");
  EXPECT_EQ(s.mode, "handheld");
  EXPECT_EQ(s.category, "mug");
  EXPECT_EQ(s.frames, 2);  // the rest is kept
  EXPECT_THROW(store.set_mark("scan", "great"), InvalidArgument);
  EXPECT_THROW(store.set_mode("scan", "flying"), InvalidArgument);
  EXPECT_THROW(store.set_mark("nosuch", "good"), InvalidArgument);
}

TEST(Recordings, RenameMovesEveryFileAndNeverOverwrites) {
  const fs::path dir = testing::make_temp_dir("recordings");
  record(dir, "a", 2);
  record(dir, "b", 2);
  RecordingStore store(dir);
  EXPECT_THROW(store.rename("a", "b"), InvalidArgument);
  EXPECT_THROW(store.rename("a", "../x"), InvalidArgument);
  store.rename("a", "chair-01");
  EXPECT_FALSE(fs::exists(dir / "a.zip"));
  EXPECT_FALSE(fs::exists(dir / "a.recording.json"));
  EXPECT_TRUE(fs::exists(dir / "chair-01.zip"));
  EXPECT_EQ(read_sidecar(dir / "chair-01.recording.json").name, "chair-01");
  EXPECT_TRUE(fs::exists(dir / "b.zip"));
}

TEST(Recordings, DeleteGoesToTheTrashAndRestoreBringsItBack) {
  const fs::path dir = testing::make_temp_dir("recordings");
  record(dir, "scan", 2);
  RecordingStore store(dir);
  store.trash("scan");
  EXPECT_TRUE(store.list().empty());
  ASSERT_EQ(store.list_trash().size(), 1u);
  EXPECT_TRUE(fs::exists(dir / "trash" / "scan.zip"));
  EXPECT_TRUE(fs::exists(dir / "trash" / "scan.recording.json"));
  // A new recording cannot take the name of one in the trash.
  EXPECT_TRUE(recording_name_taken(dir, "scan"));
  store.restore("scan");
  ASSERT_EQ(store.list().size(), 1u);
  EXPECT_EQ(store.list()[0].sidecar.frames, 2);
  EXPECT_TRUE(store.list_trash().empty());
  EXPECT_THROW(store.restore("scan"), InvalidArgument);
}

TEST(Recordings, TheCatalogsCategoriesAreOffered) {
  const fs::path dir = testing::make_temp_dir("recordings");
  {
    dataset::Catalog c = dataset::Catalog::create(dir / "ds");
    c.add_category("mug");
    c.add_category("chair");
  }
  const auto categories = catalog_categories(dir / "ds");
  EXPECT_THAT(categories, ::testing::UnorderedElementsAre("chair", "mug"));
  EXPECT_THROW(catalog_categories(dir / "nosuch"), Error);
}

// The recordings mode's reconstruct: objscan reconstruct as a child, its
// progress read from --json-progress lines, its outcome from report.json.
TEST(Jobs, AReconstructionShowsItsProgressAndOutcome) {
  const fs::path dir = testing::make_temp_dir("recordings");
  record(dir, "scan", 12);
  RecordingStore store(dir);
  const RecordingEntry e = store.list().at(0);
  auto job = start_reconstruction(testing::objscan_binary(), e);
  std::size_t max_done = 0;
  std::optional<std::size_t> total;
  for (int i = 0; i < 6000 && job->poll().running; ++i) {
    max_done = std::max(max_done, job->poll().done);
    if (job->poll().total) total = job->poll().total;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const JobProgress& p = job->poll();
  ASSERT_FALSE(p.running);
  EXPECT_TRUE(p.ok) << p.outcome;
  EXPECT_EQ(p.outcome, "success: 12 of 12 frames tracked");
  EXPECT_EQ(p.done, 12u);
  ASSERT_TRUE(total.has_value());
  EXPECT_EQ(*total, 12u);
  EXPECT_TRUE(fs::exists(dir / "scan.reconstruction" / "mesh.ply"));
  EXPECT_EQ(store.list().at(0).reconstruction_status, "success");
}

TEST(Jobs, AddingToTheCatalogRecordsTheRecordingWithItsCategoryAndMode) {
  const fs::path dir = testing::make_temp_dir("recordings");
  record(dir, "scan", 3);
  RecordingStore store(dir);
  store.set_category("scan", "mug");
  store.set_mode("scan", "stationary");
  dataset::Catalog::create(dir / "ds");
  auto job = start_catalog_add(testing::objscan_binary(), store.list().at(0), dir / "ds");
  for (int i = 0; i < 3000 && job->poll().running; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(job->poll().ok) << job->poll().outcome;
  dataset::Catalog c = dataset::Catalog::open(dir / "ds");
  const auto scan = c.find_scan("scan");
  ASSERT_TRUE(scan.has_value());
  EXPECT_EQ(scan->category, "mug");
}

}  // namespace
}  // namespace objscan::capture
