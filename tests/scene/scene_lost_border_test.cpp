// Borders without odometry (a tracking loss between fragments s and s+1):
// the pair is registered globally, never trusted; a fragment that no kept
// edge connects to fragment 0 is reported unplaced and left out of stage 4.
#include <cmath>
#include <numbers>
#include <random>
#include <utility>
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

// A lost border's guess: the true pose moved by 30 deg and 30 cm (in the world).
Pose bad_guess() {
  Vector6d xi;
  xi << Eigen::Vector3d(0.3, -1.0, 0.5).normalized() * 30.0 * kDeg, Eigen::Vector3d(1.0, 1.0, -0.5).normalized() * 0.3;
  return se3_exp(xi);
}

// A scene that overlaps nothing of the tabletop: 40 balls of 6 cm radius
// floating in a 1.5 m cube (the tabletop's one sphere is 11 cm), points ~5 mm
// apart. (Measured: global registration to fragment 0 reaches an information
// ratio of 0.07 < 0.3. Ten 3 cm balls pass the test: with few points after
// downsampling, a few balls touching the floor suffice; a planar stranger
// would pass it too.)
PointCloud balls(int count = 40, double r = 0.06, double side = 1.5, double apart_m = 0.18) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.5 * side, 0.5 * side);
  std::vector<Eigen::Vector3d> centres;
  while (centres.size() < static_cast<std::size_t>(count)) {
    const Eigen::Vector3d c(u(rng), u(rng), u(rng));
    bool apart = true;
    for (const Eigen::Vector3d& o : centres) apart = apart && (o - c).norm() > apart_m;
    if (apart) centres.push_back(c);
  }
  PointCloud cloud;
  const int n = static_cast<int>(4.0 * std::numbers::pi * r * r / (0.005 * 0.005));  // ~5 mm apart
  for (std::size_t b = 0; b < centres.size(); ++b)
    for (int k = 0; k < n; ++k) {  // Fibonacci sphere
      const double z = 1.0 - 2.0 * (k + 0.5) / n, phi = k * std::numbers::pi * (3.0 - std::sqrt(5.0));
      const Eigen::Vector3d d(std::sqrt(1 - z * z) * std::cos(phi), std::sqrt(1 - z * z) * std::sin(phi), z);
      cloud.points.push_back((centres[b] + r * d).cast<float>());
      cloud.normals.push_back(d.cast<float>());
      cloud.colors.push_back({static_cast<std::uint8_t>(40 + 20 * (b % 10)), 200,
                              static_cast<std::uint8_t>(250 - 20 * (b % 10))});
    }
  return cloud;
}

// Fragments 2 and 3 of the orbit, 3's guess 30 deg / 30 cm off. Chained, the
// pair is ICP from that guess: a trusted edge that stays wrong (the bug this
// guards against); not chained, global registration finds the true pose.
TEST(SceneLostBorder, AnUnchainedPairIsRegisteredGloballyNotTrusted) {
  const FragmentSet& set = fragment_set();
  std::vector<FragmentInput> two = {set.fragments[2], set.fragments[3]};
  const std::vector<Pose> gt = {set.world_from_fragment_gt[2], set.world_from_fragment_gt[3]};
  two[0].world_from_fragment = gt[0];
  two[1].world_from_fragment = bad_guess() * gt[1];
  const Pose truth = gt[1].inverse() * gt[0];

  const SceneRegistrationResult chained = register_fragments(two, tabletop_options());
  ASSERT_EQ(chained.pairs.size(), 1u);
  EXPECT_TRUE(chained.pairs[0].adjacent);
  EXPECT_GT(rotation_distance(chained.pairs[0].result.target_from_source, truth), 10.0 * kDeg)
      << "ICP from a 30 deg guess should not find the truth: the test premise";

  two[1].chained_to_previous = false;
  const SceneRegistrationResult res = register_fragments(two, tabletop_options());
  ASSERT_EQ(res.pairs.size(), 1u);
  const PairRegistration& p = res.pairs[0];
  EXPECT_FALSE(p.adjacent);
  EXPECT_TRUE(p.across_lost_border);
  EXPECT_EQ(p.method, "ransac+icp");
  EXPECT_TRUE(p.accepted) << p.rejected_because;
  EXPECT_THAT(p.result.target_from_source, PoseNear(truth, 1.0 * kDeg, 0.02));
  ASSERT_EQ(res.graph.edges.size(), 1u);
  EXPECT_TRUE(res.graph.edges[0].uncertain);
  EXPECT_EQ(res.placed, std::vector<bool>({true, true}));
  // The fragment's start came from that edge, not from the bad guess.
  EXPECT_LT(max_errors(res.graph.nodes, gt).first, 1.0 * kDeg);
  EXPECT_EQ(res.to_json()["pairs"][0]["across_lost_border"], true);
}

// The six-fragment orbit with the border 2-3 lost and fragments 3-5 (chained
// to each other) 30 deg / 30 cm off, plus a seventh fragment of another scene
// after a second lost border: 0-5 are placed within the bounds of the full
// orbit test, the seventh is unplaced, at every stage.
TEST(SceneLostBorder, LostBordersArePlacedByRegistrationOrReportedUnplaced) {
  const FragmentSet& set = fragment_set();
  std::vector<FragmentInput> fragments = set.fragments;
  for (std::size_t f = 3; f < fragments.size(); ++f)
    fragments[f].world_from_fragment = bad_guess() * fragments[f].world_from_fragment;
  fragments[3].chained_to_previous = false;
  FragmentInput stranger;
  stranger.cloud = balls();
  stranger.world_from_fragment = fragments.back().world_from_fragment;
  stranger.chained_to_previous = false;
  fragments.push_back(stranger);
  std::vector<Pose> start;
  for (std::size_t f = 0; f < 6; ++f) start.push_back(fragments[f].world_from_fragment);
  ASSERT_GT(max_errors(start, set.world_from_fragment_gt).first, 20.0 * kDeg);

  const SceneRegistrationResult reg = register_fragments(fragments, tabletop_options());
  const std::vector<bool> expected = {true, true, true, true, true, true, false};
  EXPECT_EQ(reg.placed, expected);
  for (const posegraph::PoseGraphEdge& e : reg.graph.edges) {
    EXPECT_FALSE(e.i == 3 && e.j == 2 && !e.uncertain) << "a lost border is never a trusted edge";
    EXPECT_FALSE(e.i == 6 || e.j == 6) << "an edge to the other scene was kept: " << e.j << "-" << e.i;
  }
  for (const PairRegistration& p : reg.pairs)
    EXPECT_EQ(p.across_lost_border, p.target == p.source + 1 && (p.target == 3 || p.target == 6));
  std::vector<Pose> placed_nodes(reg.graph.nodes.begin(), reg.graph.nodes.begin() + 6);
  const auto stage3 = max_errors(placed_nodes, set.world_from_fragment_gt);
  EXPECT_LT(stage3.first, 1.0 * kDeg);
  EXPECT_LT(stage3.second, 0.025);
  EXPECT_EQ(reg.to_json()["unplaced"], nlohmann::json::array({6}));

  const SceneRegistrationResult ref = refine_registration(fragments, reg, tabletop_options());
  EXPECT_EQ(ref.placed, expected);
  for (const PairRegistration& p : ref.pairs) EXPECT_NE(p.target, 6);
  placed_nodes.assign(ref.graph.nodes.begin(), ref.graph.nodes.begin() + 6);
  const auto stage4 = max_errors(placed_nodes, set.world_from_fragment_gt);
  EXPECT_LT(stage4.first, 1.0 * kDeg);
  EXPECT_LT(stage4.second, 0.015);
}

// placed_fragments follows the kept edges from node 0; stage 4 leaves out an
// edge between two fragments that are placed relative to each other only.
TEST(SceneLostBorder, StageFourLeavesOutEdgesOfUnplacedFragments) {
  std::vector<Pose> gt;
  std::vector<FragmentInput> fragments = three_fragments(gt);
  fragments.push_back(fragments[1]);
  SceneRegistrationResult in;
  in.graph.nodes = {gt[0], gt[1], gt[2], gt[1]};
  for (auto [i, j] : {std::pair{1, 0}, std::pair{3, 2}}) {
    posegraph::PoseGraphEdge e;
    e.i = i;
    e.j = j;
    e.i_from_j = in.graph.nodes[i].inverse() * in.graph.nodes[j];
    e.information = Matrix6d::Identity() * 100.0;
    in.graph.edges.push_back(e);
  }
  EXPECT_EQ(placed_fragments(in.graph), std::vector<bool>({true, true, false, false}));
  const SceneRegistrationResult ref = refine_registration(fragments, in, tabletop_options());
  ASSERT_EQ(ref.pairs.size(), 1u);
  EXPECT_EQ(ref.pairs[0].source, 0);
  EXPECT_EQ(ref.pairs[0].target, 1);
  EXPECT_EQ(ref.placed, std::vector<bool>({true, true, false, false}));
  EXPECT_TRUE(placed_fragments({}).empty());
}

}  // namespace
}  // namespace objscan::scene
