// Stage 4 (Open3D refine_registration.make_posegraph_for_refined_scene and
// optimize_posegraph_for_refined_scene): multi-scale ICP per kept edge, the
// information matrix from the finest scale, optimised again.
#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

#include "objscan/core/error.h"
#include "objscan/core/parallel.h"
#include "objscan/scene/graph.h"
#include "objscan/scene/pair_registration.h"
#include "objscan/scene/pair_rules.h"
#include "objscan/scene/preprocess.h"
#include "objscan/scene/scene_registration.h"

namespace objscan::scene {

namespace {

// pyramids[f][k]: fragment f at scale k (voxel_size x refine_voxel_factors[k]),
// only for fragments that some edge uses; each cloud is loaded once.
std::vector<std::vector<PreparedCloud>> build_pyramids(const std::vector<FragmentInput>& fragments,
                                                       const std::vector<bool>& used,
                                                       const SceneRegistrationOptions& options) {
  const std::size_t scales = options.refine_voxel_factors.size();
  std::vector<std::vector<PreparedCloud>> pyramids(fragments.size(), std::vector<PreparedCloud>(scales));
  parallel_for(0, static_cast<std::ptrdiff_t>(fragments.size()), [&](std::ptrdiff_t f) {
    if (!used[f]) return;
    PointCloud loaded;
    const PointCloud& cloud = fragment_cloud(fragments[f], f, loaded, "refine_registration");
    for (std::size_t k = 0; k < scales; ++k)
      pyramids[f][k] = prepare_cloud(cloud, options.voxel_size * options.refine_voxel_factors[k], false, options);
  });
  return pyramids;
}

}  // namespace

SceneRegistrationResult refine_registration(const std::vector<FragmentInput>& fragments,
                                            const SceneRegistrationResult& optimised,
                                            const SceneRegistrationOptions& options) {
  options.check();
  const posegraph::PoseGraph& in = optimised.graph;
  require(in.nodes.size() == fragments.size(), "refine_registration: {} fragments for a graph of {} nodes",
          fragments.size(), in.nodes.size());
  in.check();

  SceneRegistrationResult result;
  long long start = now_ns();
  // Only the edges among placed fragments: the others' poses are unknown.
  const std::vector<bool> placed = placed_fragments(in);
  std::vector<posegraph::PoseGraphEdge> edges;
  for (const posegraph::PoseGraphEdge& e : in.edges)
    if (placed[e.i] && placed[e.j]) edges.push_back(e);
  std::vector<bool> used(fragments.size(), false);
  for (const posegraph::PoseGraphEdge& e : edges) used[e.i] = used[e.j] = true;
  const auto pyramids = build_pyramids(fragments, used, options);
  result.preprocess_seconds = seconds_since(start);

  start = now_ns();
  result.pairs.resize(edges.size());
  parallel_for(0, static_cast<std::ptrdiff_t>(edges.size()), [&](std::ptrdiff_t k) {
    const posegraph::PoseGraphEdge& e = edges[k];
    const int s = e.j, t = e.i;
    const long long pair_start = now_ns();
    // From the optimised relative pose (Open3D starts from the stored edge).
    PairRegistration p = refine_pair(pyramids[s], pyramids[t], relative_pose(in.nodes[s], in.nodes[t]), options);
    if (p.information(5, 5) <= 0.0) {  // lost all overlap: keep the stage-2 measurement
      p.result.target_from_source = e.i_from_j;
      p.information = e.information;
      p.method += " (no overlap, stage-2 edge kept)";
    }
    p.source = s;
    p.target = t;
    p.adjacent = !e.uncertain;
    p.across_lost_border = e.uncertain && t == s + 1;
    p.seconds = seconds_since(pair_start);
    result.pairs[k] = std::move(p);
  });
  // Pairs in (source, target) order, as register_fragments reports them.
  std::stable_sort(result.pairs.begin(), result.pairs.end(), [](const PairRegistration& a, const PairRegistration& b) {
    return a.source != b.source ? a.source < b.source : a.target < b.target;
  });
  result.pairs_seconds = seconds_since(start);

  optimise_graph(in.nodes, result, options);
  return result;
}

}  // namespace objscan::scene
