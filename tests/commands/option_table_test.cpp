// The option tables: names, flags, value checks and their messages.
#include <set>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "objscan/commands/evaluate.h"
#include "objscan/commands/integrate.h"
#include "objscan/commands/reconstruct.h"
#include "objscan/commands/scan.h"

namespace objscan::commands {
namespace {

using ::testing::HasSubstr;

TEST(OptionTable, ChecksSayWhichOptionAndWhy) {
  EXPECT_EQ(check_number("fps", kNonNegative, -1), "fps must be >= 0 (got -1)");
  EXPECT_EQ(check_number("fps", kNonNegative, 0), "");
  EXPECT_EQ(check_number("voxel", kPositive, 0), "voxel must be > 0 (got 0)");
  EXPECT_EQ(check_number("stride", kAtLeastOne, 0.5), "stride must be >= 1 (got 0.5)");
  EXPECT_THAT(check_number("voxel", {}, std::nan("")), HasSubstr("voxel must be a finite number"));
  EXPECT_EQ(check_text("pipeline", one_of("fast|hifi"), "hifi"), "");
  EXPECT_EQ(check_text("pipeline", one_of("fast|hifi"), "slow"), "pipeline must be fast or hifi (got \"slow\")");
  EXPECT_EQ(check_text("g", one_of("a|b|c"), "d"), "g must be a, b or c (got \"d\")");
  EXPECT_EQ(flag_of("depth_max"), "--depth-max");
}

template <class S>
void expect_unique_names(std::span<const Option<S>> table) {
  std::set<std::string_view> names;
  for (const Option<S>& o : table) {
    EXPECT_TRUE(names.insert(o.name).second) << o.name;
    EXPECT_FALSE(o.help.empty()) << o.name;
    EXPECT_EQ(o.name.find('-'), std::string_view::npos) << o.name;  // Python keywords
  }
}

TEST(OptionTable, NamesAreUniqueAndDocumented) {
  expect_unique_names(ReconstructSettings::options());
  expect_unique_names(IntegrateSettings::options());
  expect_unique_names(ScanSettings::options());
  expect_unique_names(TrajEvalSettings::options());
  expect_unique_names(MeshEvalSettings::options());
}

TEST(OptionTable, CheckValuesReportsTheFirstBadRow) {
  ReconstructSettings s;
  EXPECT_NO_THROW(check_values(s, ReconstructSettings::options()));
  s.recovery = -2;
  s.pipeline = "slow";
  try {
    check_values(s, ReconstructSettings::options());
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "pipeline must be fast or hifi (got \"slow\")");
  }
  MeshEvalSettings m;
  m.crop_center = {1, 2};
  EXPECT_EQ(first_bad_value(m, MeshEvalSettings::options()), "crop_center takes 3 numbers");
}

}  // namespace
}  // namespace objscan::commands
