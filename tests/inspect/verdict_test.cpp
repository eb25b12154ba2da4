#include "objscan/inspect/verdict.h"

#include <gtest/gtest.h>

namespace objscan::inspect {
namespace {

TEST(Verdict, RatiosAreZeroWhenPerfectOneAtTheLimit) {
  EXPECT_DOUBLE_EQ(at_least("c", 1.0, 0.8, "").ratio, 0.0);
  EXPECT_NEAR(at_least("c", 0.8, 0.8, "").ratio, 1.0, 1e-12);
  EXPECT_NEAR(at_least("c", 0.6, 0.8, "").ratio, 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(at_most("g", 0.0, 0.1, "").ratio, 0.0);
  EXPECT_NEAR(at_most("g", 0.1, 0.1, "").ratio, 1.0, 1e-12);
  EXPECT_TRUE(at_least("c", 0.8, 0.8, "").passed);
  EXPECT_FALSE(at_most("g", 0.11, 0.1, "").passed);
}

TEST(Verdict, AcceptsWhenEveryCheckPasses) {
  const Verdict v = decide({at_least("c", 0.95, 0.8, "a"), at_most("g", 0.02, 0.1, "b")}, {});
  EXPECT_TRUE(v.accept);
  EXPECT_TRUE(v.reasons.empty());
  // The nearest limit sets the score: consistency at 0.95 of 0.8 is r = 0.25.
  EXPECT_NEAR(v.score, 1.0 - 0.5 * 0.25, 1e-12);
}

TEST(Verdict, OneFailedCheckRejectsWithItsReason) {
  const Verdict v = decide({at_least("c", 0.95, 0.8, "fine"), at_most("g", 0.3, 0.1, "doubled surfaces")}, {});
  EXPECT_FALSE(v.accept);
  ASSERT_EQ(v.reasons.size(), 1u);
  EXPECT_EQ(v.reasons[0], "doubled surfaces");
  EXPECT_LT(v.score, 0.5);
  EXPECT_EQ(v.checks.size(), 2u);
}

TEST(Verdict, FatalReasonRejectsWithScoreZero) {
  const Verdict v = decide({at_least("c", 1.0, 0.8, "")}, {"tracking was lost at frame 12"});
  EXPECT_FALSE(v.accept);
  EXPECT_EQ(v.score, 0.0);
  EXPECT_EQ(v.reasons.front(), "tracking was lost at frame 12");
}

TEST(Verdict, JsonHasTheVerdictWord) {
  const auto j = to_json(decide({at_most("g", 0.5, 0.1, "x")}, {}));
  EXPECT_EQ(j["verdict"], "reject");
  EXPECT_EQ(j["checks"][0]["name"], "g");
  EXPECT_EQ(j["checks"][0]["passed"], false);
}

}  // namespace
}  // namespace objscan::inspect
