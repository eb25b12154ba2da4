// Stages 2-4 on six synthetic fragments around a closed orbit with drift.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "objscan/scene/scene_registration.h"
#include "scene_testing.h"
#include "testing/testing.h"

namespace objscan::scene {
namespace {

using objscan::testing::PoseNear;
using namespace objscan::scene::testing;

// One run of stages 2-4 on the six fragments (the expensive part, ~8 s on
// two loaded cores). ctest runs each TEST in its own process, so one TEST
// (FullOrbit) calls the checks below on it.
struct SceneRun {
  const FragmentSet& set = fragment_set();
  SceneRegistrationResult registered = register_fragments(set.fragments, tabletop_options());
  SceneRegistrationResult refined = refine_registration(set.fragments, registered, tabletop_options());
};

// Open3D's start for stage 3: fragment 0's pose, then the adjacent pairs chained.
std::vector<Pose> chained_adjacent(const FragmentSet& set, const std::vector<PairRegistration>& pairs) {
  std::vector<Pose> nodes = {set.fragments[0].world_from_fragment};
  for (const PairRegistration& p : pairs)
    if (p.adjacent) nodes.push_back(nodes.back() * p.result.target_from_source.inverse());
  return nodes;
}

void check_stage3_corrects_the_drift(const SceneRun& r) {
  const auto [drift_r, drift_t] = max_errors(initial_poses(r.set), r.set.world_from_fragment_gt);
  ASSERT_GT(drift_r, 1.5 * kDeg);  // the fixture drifts: a test that can fail
  ASSERT_GT(drift_t, 0.06);
  ASSERT_EQ(r.registered.graph.nodes.size(), r.set.fragments.size());
  const auto [err_r, err_t] = max_errors(r.registered.graph.nodes, r.set.world_from_fragment_gt);
  EXPECT_LT(err_r, 1.0 * kDeg);
  EXPECT_LT(err_t, 0.025);
}

void check_stage4_refines(const SceneRun& r) {
  ASSERT_EQ(r.refined.graph.nodes.size(), r.set.fragments.size());
  const auto [err_r, err_t] = max_errors(r.refined.graph.nodes, r.set.world_from_fragment_gt);
  EXPECT_LT(err_r, 1.0 * kDeg);
  EXPECT_LT(err_t, 0.015);
  // Every kept edge of stage 3 is re-registered, and lands near the truth.
  EXPECT_EQ(r.refined.pairs.size(), r.registered.graph.edges.size());
  for (const PairRegistration& p : r.refined.pairs)
    EXPECT_THAT(p.result.target_from_source,
                PoseNear(gt_target_from_source(r.set, p.source, p.target), 2.0 * kDeg, 0.04))
        << p.source << "-" << p.target;
}

void check_pairs_follow_open3d_rules(const SceneRun& r) {
  const int n = static_cast<int>(r.set.fragments.size());
  ASSERT_EQ(r.registered.pairs.size(), static_cast<std::size_t>(n * (n - 1) / 2));
  int kept_loops = 0, bad_loops = 0;
  for (const PairRegistration& p : r.registered.pairs) {
    EXPECT_EQ(p.adjacent, p.target == p.source + 1);
    const Pose gt = gt_target_from_source(r.set, p.source, p.target);
    if (p.adjacent) {  // trusted edges from ICP on the odometry estimate
      EXPECT_TRUE(p.accepted && !p.pruned);
      EXPECT_THAT(p.result.target_from_source, PoseNear(gt, 0.5 * kDeg, 0.015)) << p.source << "-" << p.target;
      continue;
    }
    const bool wrong = rotation_distance(p.result.target_from_source, gt) > 5 * kDeg ||
                       translation_distance(p.result.target_from_source, gt) > 0.1;
    bad_loops += p.accepted && wrong;
    if (p.accepted && !p.pruned) {
      ++kept_loops;
      // A kept loop closure is a right one: the wrong ones were pruned.
      EXPECT_FALSE(wrong) << p.source << "-" << p.target;
      EXPECT_THAT(p.result.target_from_source, PoseNear(gt, 2.0 * kDeg, 0.05)) << p.source << "-" << p.target;
    }
  }
  EXPECT_GE(kept_loops, 2);  // the orbit closes: 0-5 at least, and 0-4
  EXPECT_GE(bad_loops, 1);   // the floor lets RANSAC accept wrong ones: the line process had work
  // The final graph holds exactly the accepted, unpruned pairs.
  const auto kept = std::count_if(r.registered.pairs.begin(), r.registered.pairs.end(),
                                  [](const PairRegistration& p) { return p.accepted && !p.pruned; });
  EXPECT_EQ(r.registered.graph.edges.size(), static_cast<std::size_t>(kept));
}

// A wrong loop closure with a strong information matrix, injected into the
// stage-2 pairs: the line process must prune it and the poses stay right.
void check_injected_false_loop_closure_is_pruned(const SceneRun& r) {
  std::vector<PairRegistration> pairs = r.registered.pairs;
  const PairRegistration* strongest = nullptr;
  for (const PairRegistration& p : pairs)
    if (!p.adjacent && p.accepted && !p.pruned && (!strongest || p.information(5, 5) > strongest->information(5, 5)))
      strongest = &p;
  ASSERT_NE(strongest, nullptr);
  PairRegistration fake = *strongest;
  fake.source = 0;
  fake.target = 3;
  Vector6d xi;
  xi << 0.0, 0.0, 25.0 * kDeg, 0.15, -0.1, 0.0;
  fake.result.target_from_source = se3_exp(xi) * gt_target_from_source(r.set, 0, 3);
  fake.rejected_because.clear();
  pairs.push_back(fake);
  const std::vector<Pose> start = chained_adjacent(r.set, pairs);
  const SceneRegistrationResult res = optimise_registrations(start, pairs, tabletop_options());
  EXPECT_TRUE(res.pairs.back().pruned);
  EXPECT_EQ(res.pairs.back().confidence, 0.0);
  const auto [err_r, err_t] = max_errors(res.graph.nodes, r.set.world_from_fragment_gt);
  EXPECT_LT(err_r, 1.0 * kDeg);
  EXPECT_LT(err_t, 0.025);
  // Without the line process it would have pulled the graph far off.
  SceneRegistrationOptions no_robust = tabletop_options();
  no_robust.edge_prune_threshold = 0.0;
  no_robust.preference_loop_closure = 1e9;  // mu huge: every l stays ~1
  const SceneRegistrationResult plain = optimise_registrations(start, pairs, no_robust);
  EXPECT_GT(max_errors(plain.graph.nodes, r.set.world_from_fragment_gt).first, 2.0 * kDeg);
}

void check_json_reports_pairs_accepted_pruned(const SceneRun& r) {
  const nlohmann::json j = r.registered.to_json();
  ASSERT_TRUE(j.contains("pairs") && j.contains("accepted") && j.contains("pruned"));
  EXPECT_EQ(j["pairs"].size(), r.registered.pairs.size());
  EXPECT_EQ(j["pairs_tried"].get<std::size_t>(), r.registered.pairs.size());
  int accepted = 0, pruned = 0;
  for (const PairRegistration& p : r.registered.pairs) accepted += p.accepted, pruned += p.pruned;
  EXPECT_EQ(j["accepted"].get<int>(), accepted);
  EXPECT_EQ(j["pruned"].get<int>(), pruned);
  EXPECT_GT(pruned, 0);
  EXPECT_EQ(j["edges"].get<std::size_t>(), r.registered.graph.edges.size());
  EXPECT_EQ(j["pairs"][0]["source"].get<int>(), 0);
  EXPECT_EQ(j["pairs"][0]["method"].get<std::string>(), "colored-icp");
}

TEST(SceneRegistration, FullOrbit) {
  const SceneRun r;
  {
    SCOPED_TRACE("stages 2-3");
    check_stage3_corrects_the_drift(r);
  }
  {
    SCOPED_TRACE("stage 4");
    check_stage4_refines(r);
  }
  {
    SCOPED_TRACE("pairs");
    check_pairs_follow_open3d_rules(r);
  }
  {
    SCOPED_TRACE("injected false loop closure");
    check_injected_false_loop_closure_is_pruned(r);
  }
  {
    SCOPED_TRACE("json");
    check_json_reports_pairs_accepted_pruned(r);
  }
}

}  // namespace
}  // namespace objscan::scene
