#include "objscan/dataset/redwood_import.h"

#include <chrono>
#include <fstream>
#include <set>

#include <nlohmann/json.hpp>

#include "objscan/core/atomic_file.h"
#include "objscan/core/error.h"
#include "objscan/dataset/stats.h"
#include "testing/testing.h"

namespace objscan::dataset {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The h-index straight from its definition, by trying every h.
int brute_force_h(const json& categories) {
  int best = 0;
  for (int h = 1; h <= static_cast<int>(categories.size()); ++h) {
    int at_least = 0;
    for (const auto& [name, ids] : categories.items())
      if (static_cast<int>(ids.size()) >= h) ++at_least;
    if (at_least >= h) best = h;
  }
  return best;
}

TEST(DatasetRedwoodImport, PublicMetadataCountsStatsAndTimings) {
  OBJSCAN_REQUIRE_SHARED(meta, "redwood-3dscan");
  const json rgbds = json::parse(read_file(meta / "rgbds.json"));
  const json cats = json::parse(read_file(meta / "categories.json"));
  const json meshes = json::parse(read_file(meta / "meshes.json"));
  std::string largest;
  std::size_t largest_n = 0, categorised = 0;
  for (const auto& [name, ids] : cats.items()) {
    categorised += ids.size();
    if (ids.size() > largest_n) largest_n = ids.size(), largest = name;
  }

  auto c = Catalog::create(objscan::testing::make_temp_dir("redwood"));
  auto t0 = std::chrono::steady_clock::now();
  const auto n = import_redwood(c, meta);
  const double import_s = seconds_since(t0);
  EXPECT_EQ(n.rgbd_scans, 10933);
  EXPECT_EQ(n.categories, 320);
  EXPECT_EQ(n.categorised, 9131);
  EXPECT_EQ(n.meshes, 441);
  EXPECT_EQ(n.rgbd_scans, static_cast<std::int64_t>(rgbds.size()));
  EXPECT_EQ(n.categorised, static_cast<std::int64_t>(categorised));
  EXPECT_EQ(n.meshes, static_cast<std::int64_t>(meshes.size()));

  t0 = std::chrono::steady_clock::now();
  ScanFilter car;
  car.categories = {"car"};
  const auto cars = c.scans(car);
  const double list_s = seconds_since(t0);
  EXPECT_EQ(cars.size(), cats["car"].size());

  t0 = std::chrono::steady_clock::now();
  const auto s = compute_stats(c);
  const double stats_s = seconds_since(t0);
  EXPECT_EQ(s.scans, 10933);
  EXPECT_EQ(s.categorised, 9131);
  EXPECT_EQ(s.categories, 320);
  EXPECT_EQ(s.meshes, 441);
  EXPECT_EQ(s.h_index, brute_force_h(cats));
  ASSERT_FALSE(s.by_category.empty());
  EXPECT_EQ(s.by_category[0].name, largest);
  EXPECT_EQ(s.by_category[0].name, "car");
  EXPECT_EQ(s.by_category[0].scans, static_cast<std::int64_t>(largest_n));
  EXPECT_EQ(s.unknown_mode, 10933);  // the public metadata carries no scan mode

  EXPECT_LT(import_s, 1.0);
  EXPECT_LT(list_s, 1.0);
  EXPECT_LT(stats_s, 1.0);
  std::cout << "import " << import_s << " s, list car " << list_s << " s, stats " << stats_s
            << " s; h-index " << s.h_index << ", car " << largest_n << "\n";

  // Importing again changes nothing.
  const auto again = import_redwood(c, meta);
  EXPECT_EQ(again.ids, n.ids);
  EXPECT_EQ(compute_stats(c).ids, s.ids);
}

void write_meta(const fs::path& dir, const std::string& rgbds, const std::string& cats,
                const std::string& meshes) {
  fs::create_directories(dir);
  write_file_atomic(dir / "rgbds.json", rgbds);
  write_file_atomic(dir / "categories.json", cats);
  write_file_atomic(dir / "meshes.json", meshes);
}

TEST(DatasetRedwoodImport, SmallMetadataAndItsFacts) {
  const auto dir = objscan::testing::make_temp_dir("redwood");
  write_meta(dir / "meta", R"(["1", "2", "3"])", R"({"mug": ["1", "2"], "car": ["4"]})", R"(["2"])");
  auto c = Catalog::create(dir / "ds");
  const auto n = import_redwood(c, dir / "meta");
  EXPECT_EQ(n.ids, 4);
  EXPECT_EQ(n.rgbd_scans, 3);
  EXPECT_EQ(n.categorised_without_rgbd, 1);
  const auto four = c.find_scan("4");
  ASSERT_TRUE(four);
  EXPECT_FALSE(four->has_rgbd);
  EXPECT_EQ(four->category, "car");
  EXPECT_TRUE(c.find_scan("2")->has_mesh);
  EXPECT_FALSE(c.find_scan("3")->category);
}

TEST(DatasetRedwoodImport, BadMetadataNamesTheFile) {
  const auto dir = objscan::testing::make_temp_dir("redwood");
  auto c = Catalog::create(dir / "ds");
  EXPECT_THROW(import_redwood(c, dir / "nowhere"), IoError);
  write_meta(dir / "a", R"(["1")", "{}", "[]");
  try {
    import_redwood(c, dir / "a");
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("rgbds.json"));
  }
  write_meta(dir / "b", R"(["1"])", R"({"mug": ["1"], "cup": ["1"]})", "[]");
  try {
    import_redwood(c, dir / "b");
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("two categories"));
  }
  write_meta(dir / "c", R"([1, 2])", "{}", "[]");
  EXPECT_THROW(import_redwood(c, dir / "c"), FormatError);
  // A number too large for any type (found by fuzz_catalog): a FormatError, not nlohmann's out_of_range.
  write_meta(dir / "d", "4199e9919", "{}", "[]");
  try {
    import_redwood(c, dir / "d");
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("rgbds.json"));
  }
  EXPECT_EQ(compute_stats(c).ids, 0);  // nothing half-imported
}

}  // namespace
}  // namespace objscan::dataset
