#include "objscan/eval/association.h"

#include "objscan/core/error.h"
#include "testing/testing.h"

namespace objscan::eval {
namespace {

Trajectory stamps(std::initializer_list<double> ts) {
  Trajectory t;
  for (double s : ts) t.push_back({s, static_cast<std::int64_t>(t.size()), Pose::Identity()});
  return t;
}

TEST(Association, NearestWithinMaxDifferenceEachUsedOnce) {
  const Trajectory gt = stamps({0.00, 0.10, 0.20, 0.30});
  // 0.105 and 0.11 both want gt 0.10: the closer one (0.105) gets it, and
  // 0.11 is too far from anything else; 0.5 matches nothing.
  const Trajectory est = stamps({0.001, 0.105, 0.11, 0.29, 0.5});
  const auto pairs = associate(gt, est);
  ASSERT_EQ(pairs.size(), 3u);
  EXPECT_EQ(pairs[0].gt, 0u);
  EXPECT_EQ(pairs[0].est, 0u);
  EXPECT_EQ(pairs[1].gt, 1u);
  EXPECT_EQ(pairs[1].est, 1u);
  EXPECT_EQ(pairs[2].gt, 3u);
  EXPECT_EQ(pairs[2].est, 3u);
}

TEST(Association, DifferenceMustBeStrictlyBelowTheMaximum) {
  // |2.25 - 2.0| = 0.25 exactly is not < 0.25; |1.2 - 1.0| is.
  const auto pairs = associate(stamps({1.0, 2.0}), stamps({1.2, 2.25}),
                               {Association::kTimestamp, 0.25, 0.0});
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].est, 0u);
  EXPECT_EQ(pairs[0].gt, 0u);
}

TEST(Association, OffsetShiftsTheEstimate) {
  const auto none = associate(stamps({10.0, 11.0}), stamps({0.0, 1.0}), {Association::kTimestamp, 0.02, 0.0});
  EXPECT_TRUE(none.empty());
  const auto shifted = associate(stamps({10.0, 11.0}), stamps({0.0, 1.0}), {Association::kTimestamp, 0.02, 10.0});
  EXPECT_EQ(shifted.size(), 2u);
}

TEST(Association, ByIndexAndAuto) {
  Trajectory gt = stamps({0, 0, 0, 0});  // no timestamps: all zero
  Trajectory est = stamps({0, 0});
  est[0].index = 3;
  est[1].index = 1;
  EXPECT_EQ(resolve_association(gt, est, Association::kAuto), Association::kIndex);
  const auto pairs = associate(gt, est);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].gt, 1u);  // sorted by index
  EXPECT_EQ(pairs[0].est, 1u);
  EXPECT_EQ(pairs[1].gt, 3u);
  EXPECT_EQ(pairs[1].est, 0u);
  EXPECT_EQ(resolve_association(stamps({1, 2}), stamps({1, 2}), Association::kAuto), Association::kTimestamp);
}

// A .log estimate (its stamps are frame indices) against a scan's ground
// truth stamped in seconds: the TUM rule would pair only the frames whose
// time is near a whole second (0, 30, 60, ... at 30 Hz); auto pairs by index.
TEST(Association, AutoPairsByIndexWhenOneSideIsStampedWithIndices) {
  Trajectory gt, est;
  for (int i = 0; i < 90; ++i) {
    gt.push_back({i / 30.0, i, Pose::Identity()});
    est.push_back({static_cast<double>(i), i, Pose::Identity()});
  }
  EXPECT_EQ(resolve_association(gt, est, Association::kAuto), Association::kIndex);
  EXPECT_EQ(resolve_association(est, gt, Association::kAuto), Association::kIndex);
  EXPECT_EQ(associate(gt, est).size(), 90u);
  EXPECT_EQ(associate(gt, est, {Association::kTimestamp, 0.02, 0.0}).size(), 3u);
  EXPECT_EQ(resolve_association(gt, gt, Association::kAuto), Association::kTimestamp);
}

TEST(Association, BadOptionsThrow) {
  EXPECT_THROW(associate(stamps({1}), stamps({1}), {Association::kTimestamp, 0.0, 0.0}), InvalidArgument);
  EXPECT_THROW(associate(stamps({1}), stamps({1}), {Association::kTimestamp, 0.02, NAN}), InvalidArgument);
}

}  // namespace
}  // namespace objscan::eval
