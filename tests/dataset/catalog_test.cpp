#include "objscan/dataset/catalog.h"

#include <fstream>

#include <fmt/format.h>

#include "objscan/core/error.h"
#include "objscan/dataset/check.h"
#include "objscan/dataset/schema.h"
#include "testing/testing.h"

namespace objscan::dataset {
namespace {

namespace fs = std::filesystem;

ScanRecord scan(const std::string& id, std::optional<std::string> category = std::nullopt) {
  ScanRecord s;
  s.id = id;
  s.category = std::move(category);
  return s;
}

TEST(DatasetCatalog, CreateMakesAVersionedWalDatabase) {
  const auto dir = objscan::testing::make_temp_dir("catalog") / "ds";
  auto c = Catalog::create(dir);
  EXPECT_TRUE(fs::exists(dir / kCatalogFileName));
  EXPECT_EQ(c.schema_version(), latest_schema_version());
  EXPECT_EQ(c.db().query_int("PRAGMA application_id"), kCatalogApplicationId);
  {
    sql::Stmt st(c.db(), "PRAGMA journal_mode");
    ASSERT_TRUE(st.step());
    EXPECT_EQ(st.text(0), "wal");
  }
  // Opening again (by folder or by file) sees the same catalog.
  c.add_category("car");
  EXPECT_TRUE(Catalog::open(dir).has_category("car"));
  EXPECT_TRUE(Catalog::open(dir / kCatalogFileName).has_category("car"));
  EXPECT_TRUE(Catalog::create(dir).has_category("car"));  // init on an existing one opens it
}

TEST(DatasetCatalog, MigratesAnOlderSchemaKeepingItsData) {
  const auto dir = objscan::testing::make_temp_dir("catalog");
  {
    sql::Db db(dir / kCatalogFileName, true);
    db.exec("PRAGMA application_id = " + std::to_string(kCatalogApplicationId));
    migrate(db, 1);  // the first schema: scans and categories only
    db.exec("INSERT INTO categories(name) VALUES('mug');"
            "INSERT INTO scans(id, category, source, added) VALUES('00001', 'mug', 'redwood', 'x')");
    EXPECT_EQ(db.query_int("PRAGMA user_version"), 1);
  }
  auto c = Catalog::open(dir);
  EXPECT_EQ(c.schema_version(), latest_schema_version());
  ASSERT_TRUE(c.find_scan("00001"));
  EXPECT_EQ(c.find_scan("00001")->category, "mug");
  RunRecord r;
  r.name = "fast";
  r.pipeline = "fast";
  r.job_command = "x";
  r.output_dir = "/tmp";
  EXPECT_EQ(c.open_run(r).name, "fast");  // the tables of later migrations exist
}

TEST(DatasetCatalog, RefusesWhatIsNotACatalog) {
  const auto dir = objscan::testing::make_temp_dir("catalog");
  // No catalog in the folder.
  try {
    Catalog::open(dir);
    FAIL();
  } catch (const IoError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("no catalog here"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr(dir.string()));
  }
  // A file that is not SQLite.
  { std::ofstream(dir / kCatalogFileName) << "hello, I am a text file and no database at all\n"; }
  try {
    Catalog::open(dir);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("not an objscan catalog"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr(kCatalogFileName));
  }
  // An SQLite database of another program: refused, and left untouched.
  fs::remove(dir / kCatalogFileName);
  { sql::Db other(dir / kCatalogFileName, true); other.exec("CREATE TABLE t(x)"); }
  EXPECT_THROW(Catalog::open(dir), FormatError);
  { sql::Db other(dir / kCatalogFileName, false); EXPECT_EQ(other.query_int("PRAGMA user_version"), 0); }
  // A catalog of a newer objscan.
  fs::remove(dir / kCatalogFileName);
  { Catalog::create(dir).db().exec("PRAGMA user_version = 99"); }
  try {
    Catalog::open(dir);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("newer"));
  }
  EXPECT_THROW(Catalog::open(dir / "missing.sqlite"), IoError);
}

TEST(DatasetCatalog, ADamagedCatalogIsRefusedAtOpenAndCheckSaysWhere) {
  const auto dir = objscan::testing::make_temp_dir("catalog_damage");
  {
    auto c = Catalog::create(dir / "ds");
    c.add_category("car");
    sql::Transaction tx(c.db());
    for (int i = 0; i < 3000; ++i) c.put_scan(scan(fmt::format("s{:05d}", i), "car"));  // many pages
    ScanRecord gone = scan("gone", "car");
    gone.path = (dir / "nowhere.zip").string();
    c.put_scan(gone);
    tx.commit();
  }
  const fs::path file = dir / "ds" / kCatalogFileName;
  CatalogCheck k = check_catalog(dir / "ds");
  EXPECT_TRUE(k.sound());
  EXPECT_EQ(k.scans, 3001u);
  EXPECT_EQ(k.scans_data_missing, 1u);
  EXPECT_THAT(k.examples, ::testing::ElementsAre(::testing::HasSubstr("scan gone")));
  // A page in the middle overwritten (a disk error, a half-finished copy).
  const auto size = fs::file_size(file);
  ASSERT_GT(size, 16u * 4096u);
  {
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(size / 2 / 4096 * 4096));
    const std::string junk(4096, '\xab');
    f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
  }
  try {
    Catalog::open(dir / "ds");
    FAIL() << "a damaged catalog was opened";
  } catch (const FormatError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("the catalog is damaged"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr(file.string()));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("objscan dataset check"));
  }
  k = check_catalog(dir / "ds");
  EXPECT_FALSE(k.sound());
  EXPECT_THAT(k.damage, ::testing::Contains(::testing::HasSubstr("Page")));
}

TEST(DatasetCatalog, FiltersByCategoryIdAndStatus) {
  auto c = Catalog::create(objscan::testing::make_temp_dir("catalog"));
  c.add_category("car");
  c.add_category("mug");
  c.put_scan(scan("a", "car"));
  c.put_scan(scan("b", "mug"));
  c.put_scan(scan("c", "car"));
  c.put_scan(scan("d"));
  auto ids = [](const std::vector<ScanRecord>& v) {
    std::vector<std::string> out;
    for (const auto& s : v) out.push_back(s.id);
    return out;
  };
  ScanFilter f;
  f.categories = {"car"};
  EXPECT_THAT(ids(c.scans(f)), ::testing::ElementsAre("a", "c"));
  f.categories = {"car", "mug"};
  EXPECT_THAT(ids(c.scans(f)), ::testing::ElementsAre("a", "b", "c"));
  f = {};
  f.ids = {"d", "b"};
  EXPECT_THAT(ids(c.scans(f)), ::testing::ElementsAre("b", "d"));

  RunRecord r;
  r.name = "r1";
  r.pipeline = "fast";
  r.job_command = "x";
  r.output_dir = "/tmp/r1";
  const auto run = c.open_run(r);
  ResultRecord res;
  res.run_id = run.id;
  res.scan_id = "a";
  res.status = Status::success;
  c.record_result(res);
  res.scan_id = "b";
  res.status = Status::failed;
  c.record_result(res);
  f = {};
  f.status = "success";
  EXPECT_THAT(ids(c.scans(f)), ::testing::ElementsAre("a"));
  f.status = "pending";
  EXPECT_THAT(ids(c.scans(f)), ::testing::ElementsAre("c", "d"));
  // A rerun's result replaces the old one and counts the attempt.
  res.status = Status::success;
  c.record_result(res);
  EXPECT_EQ(c.results(run.id).at("b").status, Status::success);
  EXPECT_EQ(c.results(run.id).at("b").attempt, 2);
}

TEST(DatasetCatalog, BadSelectionsAreClearErrors) {
  auto c = Catalog::create(objscan::testing::make_temp_dir("catalog"));
  c.add_category("car");
  c.put_scan(scan("a", "car"));
  ScanFilter f;
  f.categories = {"spaceship"};
  try {
    c.scans(f);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("no category 'spaceship'"));
  }
  f = {};
  f.ids = {"zzz"};
  EXPECT_THROW(c.scans(f), InvalidArgument);
  f = {};
  f.status = "exploded";
  EXPECT_THROW(c.scans(f), InvalidArgument);
  f.status = "success";
  EXPECT_THROW(c.scans(f), InvalidArgument);  // no run yet
  EXPECT_THROW(c.put_scan(scan("b", "spaceship")), InvalidArgument);
  EXPECT_THROW(c.require_run("nope"), InvalidArgument);
}

TEST(DatasetCatalog, PutScanKeepsTheFirstAddedTime) {
  auto c = Catalog::create(objscan::testing::make_temp_dir("catalog"));
  ScanRecord s = scan("a");
  s.added = "2016-01-01T00:00:00Z";
  c.put_scan(s);
  s.added = "2020-01-01T00:00:00Z";
  s.frames = 42;
  s.mode = ScanMode::handheld;
  c.put_scan(s);
  const auto got = c.find_scan("a");
  ASSERT_TRUE(got);
  EXPECT_EQ(got->added, "2016-01-01T00:00:00Z");
  EXPECT_EQ(got->frames, 42);
  EXPECT_EQ(got->mode, ScanMode::handheld);
}

}  // namespace
}  // namespace objscan::dataset
