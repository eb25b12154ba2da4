// JSON round trip (bit-exact), atomic writing, Open3D's format, malformed input.
#include <fstream>
#include <random>

#include "objscan/core/error.h"
#include "objscan/posegraph/optimizer.h"
#include "objscan/posegraph/pose_graph_io.h"
#include "synthetic_graph.h"
#include "testing/testing.h"

namespace objscan::posegraph {
namespace {

using ::testing::HasSubstr;

TEST(PoseGraphJson, RoundTripIsBitExact) {
  testing::SyntheticGraph s = testing::make_synthetic_graph(30, 12, 0.01, 0.02, 9);
  std::mt19937_64 rng(10);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (PoseGraphEdge& e : s.graph.edges) {
    e.confidence = u(rng);
    Matrix6d A = Matrix6d::Random();
    e.information = A * A.transpose() * 1e3 * u(rng);
  }
  const auto dir = ::objscan::testing::make_temp_dir("posegraph_json");
  const auto path = dir / "graph.json";
  write_pose_graph(path, s.graph);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1);  // no temporary left behind
  const PoseGraph back = read_pose_graph(path);
  ASSERT_EQ(back.nodes.size(), s.graph.nodes.size());
  ASSERT_EQ(back.edges.size(), s.graph.edges.size());
  for (std::size_t k = 0; k < back.nodes.size(); ++k) EXPECT_TRUE(back.nodes[k].matrix() == s.graph.nodes[k].matrix());
  for (std::size_t k = 0; k < back.edges.size(); ++k) {
    const PoseGraphEdge &a = back.edges[k], &b = s.graph.edges[k];
    EXPECT_EQ(a.i, b.i);
    EXPECT_EQ(a.j, b.j);
    EXPECT_TRUE(a.i_from_j.matrix() == b.i_from_j.matrix());
    EXPECT_TRUE(a.information == b.information);
    EXPECT_EQ(a.uncertain, b.uncertain);
    EXPECT_EQ(a.confidence, b.confidence);
  }
  EXPECT_EQ(total_chi2(back), total_chi2(s.graph));
}

TEST(PoseGraphJson, MalformedFilesNameTheFileAndField) {
  const testing::SyntheticGraph s = testing::make_synthetic_graph(4, 1, 0.0, 0.0, 11);
  const nlohmann::json good = to_json(s.graph);
  const auto dir = ::objscan::testing::make_temp_dir("posegraph_json_bad");
  std::vector<std::pair<nlohmann::json, std::string>> cases;
  nlohmann::json j = good;
  j["edges"][1]["information"].erase(0);
  cases.emplace_back(j, "edges[1].information: expected an array of 36 numbers");
  j = good;
  j["nodes"][2]["world_from_node"][0] = "x";
  cases.emplace_back(j, "nodes[2].world_from_node: element 0 is not a number");
  j = good;
  j["edges"][0]["j"] = 9;
  cases.emplace_back(j, "pose graph edge 0: nodes (0, 9) outside [0, 4)");
  j = good;
  j["nodes"][1]["world_from_node"][0] = 2.0;
  cases.emplace_back(j, "nodes[1].world_from_node: not a rigid transform");
  j = good;
  j.erase("edges");
  cases.emplace_back(j, "edges: missing \"edges\"");
  j = good;
  j["format"] = "something-else";
  cases.emplace_back(j, "neither");
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const auto path = dir / ("bad" + std::to_string(k) + ".json");
    std::ofstream(path) << cases[k].first.dump();
    try {
      read_pose_graph(path);
      ADD_FAILURE() << "case " << k << " was accepted";
    } catch (const FormatError& e) {
      EXPECT_THAT(e.what(), HasSubstr(path.string() + ": ")) << "case " << k;
      EXPECT_THAT(e.what(), HasSubstr(cases[k].second)) << "case " << k;
    }
  }
  const auto truncated = dir / "truncated.json";
  std::ofstream(truncated) << good.dump().substr(0, 50);
  EXPECT_THROW(read_pose_graph(truncated), FormatError);
  // A number too large for a double: nlohmann's out_of_range becomes the file's FormatError.
  const auto overflow = dir / "overflow.json";
  std::ofstream(overflow) << R"({"format": "objscan-pose-graph", "version": 1e99999})";
  EXPECT_THROW(read_pose_graph(overflow), FormatError);
  EXPECT_THROW(read_pose_graph(dir / "missing.json"), IoError);
}

TEST(PoseGraphJson, ReadsOpen3dPoseGraphs) {
  OBJSCAN_REQUIRE_SHARED(dir, "icl-nuim-livingroom1-clean/test_fragments");
  const PoseGraph g = read_pose_graph(dir / "fragment_000.json");
  ASSERT_EQ(g.nodes.size(), 100u);
  ASSERT_EQ(g.edges.size(), 218u);
  EXPECT_EQ(g.num_uncertain_edges(), 119u);
  // Open3D's odometry edges link consecutive frames: target = source + 1 (i = j + 1) and
  // their measurement matches the node poses (chi2 small against the information).
  EXPECT_EQ(g.edges[0].j, 0);
  EXPECT_EQ(g.edges[0].i, 1);
  EXPECT_LT(edge_chi2(g, g.edges[0]), 1.0);
}

}  // namespace
}  // namespace objscan::posegraph
