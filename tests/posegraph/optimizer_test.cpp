// Levenberg-Marquardt on synthetic graphs with ground truth and on the g2o
// benchmarks in ../shared/data/g2o-posegraphs.
#include <cstdlib>

#include "objscan/core/error.h"
#include "objscan/core/parallel.h"
#include "objscan/posegraph/g2o_io.h"
#include "objscan/posegraph/optimizer.h"
#include "synthetic_graph.h"
#include "testing/testing.h"

namespace objscan::posegraph {
namespace {

using testing::make_synthetic_graph;
using testing::max_position_difference;

TEST(Optimizer, RecoversTheTruthFromExactMeasurements) {
  testing::SyntheticGraph s = make_synthetic_graph(80, 60, 0.0, 0.0, 1);
  ASSERT_GT(max_position_difference(s.graph.nodes, s.truth), 0.3);  // the initial guess drifts
  const LmResult r = optimize_pose_graph(s.graph);
  EXPECT_TRUE(r.converged) << r.stop_reason;
  EXPECT_LT(r.final_chi2, 1e-12 * r.initial_chi2);
  for (std::size_t k = 0; k < s.truth.size(); ++k)
    EXPECT_THAT(s.graph.nodes[k], ::objscan::testing::PoseNear(s.truth[k], 1e-7, 1e-7)) << "node " << k;
}

TEST(Optimizer, KeepsTheFixedNodeAndLowersNoisyObjective) {
  testing::SyntheticGraph s = make_synthetic_graph(60, 40, 0.01, 0.02, 2);
  LmOptions o;
  o.fixed_node = 17;
  const Pose fixed = s.graph.nodes[17];
  const LmResult r = optimize_pose_graph(s.graph, o);
  EXPECT_TRUE(r.converged);
  EXPECT_TRUE(s.graph.nodes[17].matrix() == fixed.matrix());
  // chi2 of 6 (n_edges - n_nodes + 1) degrees of freedom: about 6 * 41 at the optimum.
  EXPECT_LT(r.final_chi2, 2.0 * 6 * 41);
  EXPECT_LT(r.final_chi2, 1e-2 * r.initial_chi2);
}

TEST(Optimizer, BitIdenticalForAnyThreadCount) {
  const testing::SyntheticGraph s = make_synthetic_graph(120, 100, 0.01, 0.02, 3);
  std::vector<PoseGraph> results;
  for (const int threads : {2, 2, 1}) {
    const ThreadLimit limit(threads);
    PoseGraph g = s.graph;
    LmOptions o;
    o.line_process_weight = 20.0;  // exercise the robust path too
    optimize_pose_graph(g, o);
    results.push_back(g);
  }
  for (std::size_t r = 1; r < results.size(); ++r) {
    for (std::size_t k = 0; k < s.truth.size(); ++k)
      ASSERT_TRUE(results[r].nodes[k].matrix() == results[0].nodes[k].matrix()) << "run " << r << " node " << k;
    for (std::size_t k = 0; k < s.graph.edges.size(); ++k)
      ASSERT_EQ(results[r].edges[k].confidence, results[0].edges[k].confidence);
  }
}

TEST(Optimizer, RejectsBadOptions) {
  testing::SyntheticGraph s = make_synthetic_graph(10, 2, 0.0, 0.0, 4);
  LmOptions o;
  o.fixed_node = 10;
  EXPECT_THROW(optimize_pose_graph(s.graph, o), InvalidArgument);
  o = LmOptions{};
  o.initial_lambda = 0;
  EXPECT_THROW(optimize_pose_graph(s.graph, o), InvalidArgument);
  s.graph.edges[0].j = 0;
  EXPECT_THROW(optimize_pose_graph(s.graph), InvalidArgument);
}

// The recorded final chi2 (this optimiser, g2o's meaning of the information
// matrix) and, for the Ceres convention, twice the final cost Ceres'
// pose_graph_3d reported from the same initial guess (borglab/gtsam#248):
// parking-garage 6.341883e-01, torus3d 2.255619e+04, sphere_bignoise 1.478348e+06.
struct Benchmark {
  const char* name;
  double g2o_chi2;    // recorded here
  double ceres_cost;  // published, 0.5 * chi2
};

void check_benchmark(const std::filesystem::path& dir, const Benchmark& b, double tol, const LmOptions& o = {}) {
  const auto file = dir / "pose_graph/3D" / (std::string(b.name) + ".g2o");
  G2oGraph g = read_g2o(file);
  const LmResult r = optimize_pose_graph(g.graph, o);
  EXPECT_TRUE(r.converged) << b.name << ": " << r.stop_reason;
  EXPECT_NEAR(r.final_chi2, b.g2o_chi2, tol * b.g2o_chi2) << b.name;
  if (b.ceres_cost > 0) {
    G2oGraph c = read_g2o(file, {G2oConvention::ceres, true});
    const LmResult rc = optimize_pose_graph(c.graph);
    EXPECT_TRUE(rc.converged) << b.name << ": " << rc.stop_reason;
    EXPECT_NEAR(rc.final_chi2, 2.0 * b.ceres_cost, tol * 2.0 * b.ceres_cost) << b.name << " (Ceres convention)";
  }
}

TEST(G2oBenchmarks, ParkingGarageConvergesToTheRecordedAndPublishedChi2) {
  OBJSCAN_REQUIRE_SHARED(dir, "g2o-posegraphs");
  check_benchmark(dir, {"parking-garage", 1.238691, 6.341883e-01}, 1e-4);
}

// Minutes on two loaded cores: run with OBJSCAN_POSEGRAPH_BIG=1.
TEST(G2oBenchmarks, BigGraphsConvergeToTheRecordedChi2) {
  OBJSCAN_REQUIRE_SHARED(dir, "g2o-posegraphs");
  if (std::getenv("OBJSCAN_POSEGRAPH_BIG") == nullptr) GTEST_SKIP() << "set OBJSCAN_POSEGRAPH_BIG=1 (slow)";
  // cubicle: read_g2o projects its indefinite information matrices onto the PSD cone.
  for (const Benchmark& b : {Benchmark{"torus3D", 24010.28, 0.0}, Benchmark{"cubicle", 2398.986, 0.0}})
    check_benchmark(dir, b, 1e-4);
  // sphere_bignoise_vertex3 needs 187 iterations (the default cap is 100) and
  // ends in a higher minimum than Ceres' 1.478e6 from the same start.
  LmOptions long_run;
  long_run.max_iterations = 300;
  check_benchmark(dir, {"sphere_bignoise_vertex3", 1.76225e6, 0.0}, 1e-4, long_run);
}

}  // namespace
}  // namespace objscan::posegraph
