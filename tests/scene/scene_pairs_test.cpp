// Scene registration on small inputs: the edge convention, each global
// method, the fallback without colours, determinism, few fragments, options.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "objscan/core/error.h"
#include "objscan/scene/pair_rules.h"
#include "objscan/scene/scene_registration.h"
#include "scene_testing.h"
#include "testing/testing.h"

namespace objscan::scene {
namespace {

using objscan::testing::PoseNear;
using namespace objscan::scene::testing;

// Exact measurements from perturbed starting poses: the optimum is the truth
// only with the edge convention of pose_graph.h (i = target, j = source).
TEST(SceneRegistration, EdgeConventionRecoversExactMeasurements) {
  const FragmentSet& set = fragment_set();
  std::vector<PairRegistration> pairs;
  const int n = static_cast<int>(set.fragments.size());
  for (int s = 0; s < n; ++s)
    for (int t = s + 1; t < std::min(n, s + 3); ++t) {
      PairRegistration p;
      p.source = s;
      p.target = t;
      p.adjacent = t == s + 1;
      p.accepted = true;
      p.result.target_from_source = gt_target_from_source(set, s, t);
      p.information = Matrix6d::Identity() * 1000.0;
      p.information.topLeftCorner<3, 3>() *= 4.0;
      pairs.push_back(p);
    }
  const SceneRegistrationResult res = optimise_registrations(initial_poses(set), pairs, tabletop_options());
  for (const PairRegistration& p : res.pairs) EXPECT_FALSE(p.pruned);
  const auto [err_r, err_t] = max_errors(res.graph.nodes, set.world_from_fragment_gt);
  EXPECT_LT(err_r, 1e-6);
  EXPECT_LT(err_t, 1e-6);
}

// Fragments 3, 4, 5 of the orbit as a sequence of three: the pair (0, 2) is
// the loop closure 3-5, found by each global method. (On 4, 5, 0 FGR's
// result slides 17 cm along the floor; the line process prunes it.)
class GlobalMethods : public ::testing::TestWithParam<GlobalMethod> {};


TEST_P(GlobalMethods, FindTheLoopClosure) {
  std::vector<Pose> gt;
  const std::vector<FragmentInput> fragments = three_fragments(gt);
  SceneRegistrationOptions o = tabletop_options();
  o.global_method = GetParam();
  const SceneRegistrationResult res = register_fragments(fragments, o);
  ASSERT_EQ(res.pairs.size(), 3u);
  const PairRegistration& loop = res.pairs[1];
  ASSERT_EQ(loop.source, 0);
  ASSERT_EQ(loop.target, 2);
  EXPECT_EQ(loop.method, std::string(to_string(GetParam())) + "+icp");
  EXPECT_TRUE(loop.accepted && !loop.pruned) << loop.rejected_because;
  EXPECT_THAT(loop.result.target_from_source, PoseNear(gt[2].inverse() * gt[0], 1.0 * kDeg, 0.02));
  const auto [err_r, err_t] = max_errors(res.graph.nodes, gt);
  EXPECT_LT(err_r, 1.0 * kDeg);
  EXPECT_LT(err_t, 0.02);
}

INSTANTIATE_TEST_SUITE_P(SceneRegistration, GlobalMethods,
                         ::testing::Values(GlobalMethod::kRansac, GlobalMethod::kFgr),
                         [](const auto& info) { return std::string(to_string(info.param)); });

// Without colours coloured ICP cannot run: point-to-plane instead. (Here the
// geometric-only loop closure 3-5 slides ~5 deg / 9 cm along the floor and
// the symmetric objects, and one loop closure is too few for the line
// process to tell: only the adjacent pairs are checked.)
TEST(SceneRegistration, WithoutColoursFallsBackToPointToPlane) {
  std::vector<Pose> gt;
  std::vector<FragmentInput> fragments = three_fragments(gt);
  for (FragmentInput& f : fragments) f.cloud.colors.clear();
  const SceneRegistrationResult res = register_fragments(fragments, tabletop_options());
  ASSERT_EQ(res.pairs.size(), 3u);
  EXPECT_EQ(res.pairs[1].method, "ransac+icp");
  for (const PairRegistration& p : res.pairs) {
    if (!p.adjacent) continue;
    EXPECT_EQ(p.method, "icp");
    EXPECT_THAT(p.result.target_from_source, PoseNear(gt[p.target].inverse() * gt[p.source], 0.75 * kDeg, 0.015));
  }
}

// Same input, seed and threads: the same bits, stages 2-4 (pairs run in parallel).
TEST(SceneRegistration, DeterministicForSeedAndThreads) {
  std::vector<Pose> gt;
  const std::vector<FragmentInput> fragments = three_fragments(gt);
  const auto o = tabletop_options();
  const SceneRegistrationResult a = register_fragments(fragments, o), b = register_fragments(fragments, o);
  const SceneRegistrationResult ra = refine_registration(fragments, a, o), rb = refine_registration(fragments, b, o);
  ASSERT_EQ(a.graph.nodes.size(), 3u);
  ASSERT_EQ(ra.graph.nodes.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_TRUE(a.graph.nodes[k].matrix() == b.graph.nodes[k].matrix()) << "node " << k;
    EXPECT_TRUE(ra.graph.nodes[k].matrix() == rb.graph.nodes[k].matrix()) << "refined node " << k;
  }
  ASSERT_EQ(a.pairs.size(), b.pairs.size());
  for (std::size_t k = 0; k < a.pairs.size(); ++k) {
    EXPECT_TRUE(a.pairs[k].result.target_from_source.matrix() == b.pairs[k].result.target_from_source.matrix());
    EXPECT_TRUE(a.pairs[k].information == b.pairs[k].information);
    EXPECT_EQ(a.pairs[k].accepted, b.pairs[k].accepted);
  }
  // Another seed draws other RANSAC hypotheses (the pair seeds differ).
  EXPECT_NE(pair_seed(0, 0, 2), pair_seed(1, 0, 2));
  EXPECT_NE(pair_seed(0, 0, 2), pair_seed(0, 2, 0));
}

TEST(SceneRegistration, LoadedCloudsGiveTheSameResultEachLoadedOncePerStage) {
  // The hifi pipeline gives its fragments as loaders (clouds on disk) so
  // that memory does not grow with them: same result, bit for bit.
  std::vector<Pose> gt;
  const std::vector<FragmentInput> in_memory = three_fragments(gt);
  std::vector<std::atomic<int>> loads(in_memory.size());
  std::vector<FragmentInput> lazy = in_memory;
  for (std::size_t f = 0; f < lazy.size(); ++f) {
    lazy[f].cloud = PointCloud{};
    lazy[f].load = [&, f] {
      ++loads[f];
      return in_memory[f].cloud;
    };
  }
  const auto o = tabletop_options();
  const SceneRegistrationResult a = register_fragments(in_memory, o), b = register_fragments(lazy, o);
  for (const auto& n : loads) EXPECT_EQ(n.load(), 1);
  const SceneRegistrationResult ra = refine_registration(in_memory, a, o), rb = refine_registration(lazy, b, o);
  for (const auto& n : loads) EXPECT_EQ(n.load(), 2);
  ASSERT_EQ(rb.graph.nodes.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_TRUE(a.graph.nodes[k].matrix() == b.graph.nodes[k].matrix()) << "node " << k;
    EXPECT_TRUE(ra.graph.nodes[k].matrix() == rb.graph.nodes[k].matrix()) << "refined node " << k;
  }
  // A loader that gives nothing is an error naming the fragment.
  lazy[1].load = [] { return PointCloud{}; };
  try {
    register_fragments(lazy, o);
    ADD_FAILURE() << "an empty loaded cloud was accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("scene registration: fragment 1 has an empty cloud"));
  }
}

TEST(SceneRegistration, FewFragments) {
  EXPECT_TRUE(register_fragments({}).graph.nodes.empty());
  const FragmentSet& set = fragment_set();
  std::vector<FragmentInput> one = {set.fragments[2]};
  const SceneRegistrationResult res = register_fragments(one, tabletop_options());
  ASSERT_EQ(res.graph.nodes.size(), 1u);
  EXPECT_TRUE(res.graph.nodes[0].isApprox(one[0].world_from_fragment));
  EXPECT_TRUE(res.pairs.empty());
  std::vector<FragmentInput> empty_cloud = {set.fragments[0], FragmentInput{}};
  EXPECT_THROW(register_fragments(empty_cloud, tabletop_options()), InvalidArgument);
  // refine_registration needs the graph of these fragments.
  SceneRegistrationResult six;
  six.graph.nodes.resize(6, Pose::Identity());
  EXPECT_THROW(refine_registration(one, six, tabletop_options()), InvalidArgument);
}

// Each bad field throws InvalidArgument naming it.
TEST(SceneRegistrationOptions, CheckNamesTheField) {
  EXPECT_NO_THROW(SceneRegistrationOptions{}.check());
  const auto expect_names = [](const char* field, auto mutate) {
    SceneRegistrationOptions o;
    mutate(o);
    try {
      o.check();
      ADD_FAILURE() << field << " accepted";
    } catch (const InvalidArgument& e) {
      EXPECT_THAT(e.what(), ::testing::HasSubstr(field));
    }
  };
  expect_names("voxel_size", [](auto& o) { o.voxel_size = 0; });
  expect_names("voxel_size", [](auto& o) { o.voxel_size = std::nan(""); });
  expect_names("normal_radius_factor", [](auto& o) { o.normal_radius_factor = -1; });
  expect_names("normal_max_nn", [](auto& o) { o.normal_max_nn = 2; });
  expect_names("fpfh_radius_factor", [](auto& o) { o.fpfh_radius_factor = 0; });
  expect_names("fpfh_max_nn", [](auto& o) { o.fpfh_max_nn = 1; });
  expect_names("distance_factor", [](auto& o) { o.distance_factor = 0; });
  expect_names("adjacent_icp_iterations", [](auto& o) { o.adjacent_icp_iterations = 0; });
  expect_names("ransac_n", [](auto& o) { o.ransac_n = 5; });
  expect_names("ransac_edge_length_similarity", [](auto& o) { o.ransac_edge_length_similarity = 1.5; });
  expect_names("ransac_max_iterations", [](auto& o) { o.ransac_max_iterations = 0; });
  expect_names("ransac_confidence", [](auto& o) { o.ransac_confidence = 1.0; });
  expect_names("loop_icp_iterations", [](auto& o) { o.loop_icp_iterations = -1; });
  expect_names("min_information_ratio", [](auto& o) { o.min_information_ratio = -0.1; });
  expect_names("min_loop_fitness", [](auto& o) { o.min_loop_fitness = 2; });
  expect_names("max_pair_gap", [](auto& o) { o.max_pair_gap = -1; });
  expect_names("preference_loop_closure", [](auto& o) { o.preference_loop_closure = 0; });
  expect_names("edge_prune_threshold", [](auto& o) { o.edge_prune_threshold = 1.5; });
  expect_names("refine_iterations", [](auto& o) { o.refine_iterations = {50}; });
  expect_names("refine_voxel_factors", [](auto& o) { o.refine_voxel_factors = {}; });
  expect_names("refine_voxel_factors", [](auto& o) { o.refine_voxel_factors = {1.0, -0.5, 0.25}; });
  expect_names("refine_iterations", [](auto& o) { o.refine_iterations = {50, 0, 14}; });
  expect_names("max_iterations", [](auto& o) { o.lm.max_iterations = -1; });
  SceneRegistrationOptions changed;
  changed.loop_icp_iterations = 7;
  changed.refine_iterations = {5, 5, 5};
  EXPECT_EQ(to_json(changed)["loop_icp_iterations"], 7);
  EXPECT_NE(to_json(changed).dump(), to_json(SceneRegistrationOptions{}).dump());
  EXPECT_EQ(parse_global_method("fgr"), GlobalMethod::kFgr);
  EXPECT_STREQ(to_string(parse_global_method("ransac")), "ransac");
  EXPECT_THROW(parse_global_method("icp"), InvalidArgument);
}

}  // namespace
}  // namespace objscan::scene
