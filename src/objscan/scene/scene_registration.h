// Scene-level registration of fragments, stages 2-4 of the high-fidelity
// pipeline (Choi, Zhou, Koltun, "Robust Reconstruction of Indoor Scenes",
// CVPR 2015, sec. 3-5; Open3D's register_fragments / refine_registration):
//   2. register fragment pairs: adjacent pairs (s, s+1) from the odometry
//      estimate refined by ICP; non-adjacent pairs by global registration
//      (FPFH + RANSAC or FGR), accepted by fitness / information tests; a
//      border without odometry (tracking lost, FragmentInput::chained_to_previous
//      false) is registered like a non-adjacent pair, never trusted;
//   3. the fragment pose graph (adjacent edges trusted, non-adjacent edges
//      uncertain) optimised with line processes, false loop closures pruned;
//      fragments not connected to fragment 0 by the kept edges are unplaced;
//   4. the kept edges refined by multi-scale coloured ICP (Park 2017) from
//      the optimised poses, and the graph optimised again.
// Deterministic for a given input, options (seed) and thread count.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "objscan/core/geometry.h"
#include "objscan/core/se3.h"
#include "objscan/posegraph/global_optimization.h"
#include "objscan/posegraph/pose_graph.h"
#include "objscan/registration/icp.h"
#include "objscan/registration/types.h"

namespace objscan::scene {

// One fragment as stage 1 delivers it.
struct FragmentInput {
  PointCloud cloud;                         // points + normals + colours, in the fragment's frame (its first camera)
  Pose world_from_fragment = Pose::Identity();  // initial estimate from the chained odometry (fragment 0: identity)
  // The border (s-1, s) has odometry: world_from_fragment is chained to
  // fragment s-1's. false after a tracking loss: the pose relative to s-1 is
  // unknown (world_from_fragment only a guess), so the pair (s-1, s) is
  // registered globally like a non-adjacent pair, an uncertain edge.
  // Ignored for fragment 0.
  bool chained_to_previous = true;
  // Instead of `cloud`: loads it when a stage needs it (the hifi pipeline's
  // fragments on disk), so that a stage holds one full cloud per thread,
  // not all of them. Called once per fragment by stages 2 and 4.
  std::function<PointCloud()> load;
};

enum class GlobalMethod { kRansac, kFgr };
const char* to_string(GlobalMethod method);
// "ransac" or "fgr"; throws InvalidArgument otherwise.
GlobalMethod parse_global_method(const std::string& name);

// How one pair was registered (stage 2 or 4).
struct PairRegistration {
  int source = 0;                  // fragment index s
  int target = 0;                  // fragment index t (> s)
  bool adjacent = false;           // t == s + 1, border chained: odometry + ICP, a trusted edge
  bool across_lost_border = false; // t == s + 1, border not chained: registered globally, uncertain
  bool accepted = false;           // passed the tests, an edge of the graph (unless pruned)
  bool pruned = false;             // accepted, then removed by the line process (stage 3 / 4)
  double confidence = 1.0;         // line process l after optimisation (1 for trusted edges, 0 if pruned)
  std::string method;              // "colored-icp", "icp" (point-to-plane), "ransac+icp", "fgr+icp", "odometry", ...
  registration::RegistrationResult result;  // target_from_source, fitness, rmse
  Matrix6d information = Matrix6d::Zero();  // of the alignment (registration::information_matrix)
  std::string rejected_because;    // why not accepted or pruned (empty if an edge of the final graph)
  double seconds = 0.0;            // wall time of this pair's registration
};

struct SceneRegistrationResult {
  posegraph::PoseGraph graph;       // nodes world_from_fragment, the accepted edges (after pruning)
  std::vector<PairRegistration> pairs;  // every pair tried (stage 4: each kept edge), in (source, target) order
  posegraph::GlobalOptimizationResult optimisation;
  // placed[f]: fragment f is connected to fragment 0 through graph.edges, so
  // its pose is known (placed_fragments); the others' nodes are meaningless.
  std::vector<bool> placed;
  double preprocess_seconds = 0.0;  // downsampling, normals, FPFH of all fragments
  double pairs_seconds = 0.0;       // registering all pairs (wall, in parallel)
  double optimise_seconds = 0.0;    // global_optimization
  // For report.json: counts (pairs, accepted, loop_closures, pruned), the
  // line process weight, per-stage seconds and one entry per pair.
  nlohmann::json to_json() const;
};

struct SceneRegistrationOptions {
  double voxel_size = 0.05;                  // m: downsampling for features / ICP (Open3D config "voxel_size")
  GlobalMethod global_method = GlobalMethod::kRansac;  // non-adjacent pairs (Open3D "global_registration")
  // Per-fragment preprocessing (Open3D register_fragments.preprocess_point_cloud).
  double normal_radius_factor = 2.0;         // normals: radius in voxels, > 0 (Open3D: 2)
  int normal_max_nn = 30;                    // normals: neighbours at most, >= 3 (Open3D: 30)
  double fpfh_radius_factor = 5.0;           // FPFH radius in voxels, > 0 (Open3D: 5)
  int fpfh_max_nn = 100;                     // FPFH neighbours at most, >= 2 (Open3D: 100)
  // Distances: global registration inlier threshold, the information
  // matrices and the line process's tau are distance_factor x voxel_size.
  double distance_factor = 1.4;              // > 0 (Open3D: 1.4)
  // Stage 2, adjacent pairs (s, s+1): ICP from the odometry estimate at one scale.
  registration::IcpMethod icp_method = registration::IcpMethod::kColored;  // Open3D "icp_method": "color"
  int adjacent_icp_iterations = 50;          // >= 1 (Open3D: 50)
  // Stage 2, non-adjacent pairs: RANSAC on FPFH matches (Open3D's checkers:
  // edge length 0.9, distance) or FGR; accepted if information(5,5) (the
  // inlier count) / min(#source, #target points) >= min_information_ratio.
  int ransac_n = 3;                          // correspondences per hypothesis, 3 or 4 (Open3D: 4)
  bool ransac_mutual_filter = true;          // mutual feature matches only (Open3D 0.16: false)
  double ransac_edge_length_similarity = 0.9;// edge-length checker, in (0, 1] (Open3D: 0.9)
  int ransac_max_iterations = 100000;        // hypotheses at most, >= 1 (Open3D: 1e6)
  double ransac_confidence = 0.999;          // early-termination confidence, in (0, 1) (Open3D: 0.999)
  // objscan: ICP (icp_method, as for adjacent pairs) on the global result
  // before the test, so the test and the edge see a converged alignment.
  int loop_icp_iterations = 30;              // >= 0; 0 = none (Open3D: none, it waits for stage 4)
  double min_information_ratio = 0.3;        // acceptance test above, >= 0 (Open3D: 0.3)
  double min_loop_fitness = 0.0;             // also require this fitness of a loop closure, in [0, 1] (Open3D: none)
  int max_pair_gap = 0;                      // only pairs with t - s <= this (0: all pairs, as Open3D), >= 0
  // Stages 3 and 4: robust global optimisation (Open3D optimize_posegraph_for_scene).
  double preference_loop_closure = 5.0;      // > 0 (Open3D "preference_loop_closure_registration": 5)
  double edge_prune_threshold = 0.25;        // l below this prunes an uncertain edge, in [0, 1] (Open3D: 0.25)
  posegraph::LmOptions lm;                   // solver settings (its line_process_weight is derived)
  // Stage 4: multi-scale ICP per kept edge, scale k at voxel_size x
  // refine_voxel_factors[k] for refine_iterations[k] iterations; coloured
  // ICP matches within that scale's voxel, the others within
  // distance_factor x voxel_size (Open3D refine_registration); the
  // information matrix from the finest scale at distance_factor x its voxel.
  std::vector<double> refine_voxel_factors = {1.0, 0.5, 0.25};  // coarse to fine, each > 0 (Open3D: 1, 1/2, 1/4)
  std::vector<int> refine_iterations = {50, 30, 14};             // same length, each >= 1 (Open3D: 50, 30, 14)
  std::uint64_t seed = 0;                    // RANSAC / FGR seed; pair (s, t) uses pair_seed(seed, s, t)

  // Throws InvalidArgument naming the field.
  void check() const;
};

// Every field, by name (for a report or a resume digest: it follows new fields).
nlohmann::json to_json(const SceneRegistrationOptions& options);

// Which nodes are connected to node 0 through the graph's edges: the
// fragments whose pose relative to fragment 0 (the world) is known.
std::vector<bool> placed_fragments(const posegraph::PoseGraph& graph);

// Stages 2 and 3: registers all pairs, builds and optimises the graph.
// The graph's nodes start from fragments[0].world_from_fragment chained
// with the adjacent ICP results (as Open3D); a fragment not chained to its
// predecessor starts from its strongest accepted loop closure (largest
// information(5, 5)) to an already placed fragment, or where the input puts
// it if it has none (then it is not placed). Edge (i = t, j = s) measures
// t_from_s with information_matrix(source s, target t) (pose_graph.h).
// Throws InvalidArgument for bad options or an empty cloud.
SceneRegistrationResult register_fragments(const std::vector<FragmentInput>& fragments,
                                           const SceneRegistrationOptions& options = {});

// Stage 3 alone, from pair results (e.g. stage 2's, read back from a file on
// resume, or edited): the graph over `nodes` (world_from_fragment) with one
// edge per accepted pair, optimised with line processes; returns the pairs
// with pruned / confidence set. Throws InvalidArgument for bad options or a
// pair naming a node out of range.
SceneRegistrationResult optimise_registrations(std::vector<Pose> nodes, std::vector<PairRegistration> pairs,
                                               const SceneRegistrationOptions& options = {});

// Stage 4: re-registers the kept edges of `optimised` by multi-scale coloured
// ICP from the optimised poses, optimises again (nodes start at the
// optimised poses; loop closures stay uncertain, so the line process can
// still prune one). Point-to-plane where a cloud has no colours. Edges
// between fragments that are not placed (placed_fragments of `optimised`'s
// graph) are left out: those fragments stay unplaced.
SceneRegistrationResult refine_registration(const std::vector<FragmentInput>& fragments,
                                            const SceneRegistrationResult& optimised,
                                            const SceneRegistrationOptions& options = {});

}  // namespace objscan::scene
