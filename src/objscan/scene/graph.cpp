#include "objscan/scene/graph.h"

#include <cassert>
#include <chrono>
#include <cstddef>
#include <utility>

#include "objscan/core/error.h"

namespace objscan::scene {

long long now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

double seconds_since(long long start_ns) { return static_cast<double>(now_ns() - start_ns) * 1e-9; }

namespace {

posegraph::GlobalOptimizationOptions global_options(const SceneRegistrationOptions& o) {
  posegraph::GlobalOptimizationOptions g;
  g.lm = o.lm;
  g.preference_loop_closure = o.preference_loop_closure;
  g.max_correspondence_distance = o.distance_factor * o.voxel_size;
  g.edge_prune_threshold = o.edge_prune_threshold;
  return g;
}

}  // namespace

std::vector<bool> placed_fragments(const posegraph::PoseGraph& graph) {
  const std::size_t n = graph.nodes.size();
  std::vector<std::vector<int>> neighbours(n);
  for (const posegraph::PoseGraphEdge& e : graph.edges) {
    assert(e.i >= 0 && e.j >= 0 && static_cast<std::size_t>(e.i) < n && static_cast<std::size_t>(e.j) < n);
    neighbours[e.i].push_back(e.j);
    neighbours[e.j].push_back(e.i);
  }
  std::vector<bool> placed(n, false);
  if (n == 0) return placed;
  std::vector<int> stack = {0};
  placed[0] = true;
  while (!stack.empty()) {
    const int a = stack.back();
    stack.pop_back();
    for (int b : neighbours[a])
      if (!placed[b]) placed[b] = true, stack.push_back(b);
  }
  return placed;
}

void optimise_graph(std::vector<Pose> nodes, SceneRegistrationResult& result, const SceneRegistrationOptions& options) {
  const long long start = now_ns();
  posegraph::PoseGraph& graph = result.graph;
  graph = {};
  graph.nodes = std::move(nodes);
  std::vector<std::size_t> pair_of_edge;
  for (std::size_t k = 0; k < result.pairs.size(); ++k) {
    PairRegistration& p = result.pairs[k];
    p.pruned = false;
    p.confidence = 1.0;
    if (!p.accepted) continue;
    posegraph::PoseGraphEdge e;
    e.i = p.target;
    e.j = p.source;
    e.i_from_j = p.result.target_from_source;
    e.information = 0.5 * (p.information + p.information.transpose());
    e.uncertain = !p.adjacent;
    graph.edges.push_back(e);
    pair_of_edge.push_back(k);
  }
  result.optimisation = {};
  if (graph.edges.empty()) {
    result.placed = placed_fragments(graph);
    result.optimise_seconds = seconds_since(start);
    return;
  }
  result.optimisation = posegraph::global_optimization(graph, global_options(options));
  // Pruned edges (ascending indices into the input edges) leave the graph;
  // the kept ones stay in order and carry their line process.
  std::vector<bool> pruned(pair_of_edge.size(), false);
  for (std::size_t e : result.optimisation.pruned_edges) {
    pruned[e] = true;
    PairRegistration& p = result.pairs[pair_of_edge[e]];
    p.pruned = true;
    p.confidence = 0.0;
    p.rejected_because = "pruned by the line process";
  }
  std::size_t kept = 0;
  for (std::size_t e = 0; e < pair_of_edge.size(); ++e)
    if (!pruned[e]) result.pairs[pair_of_edge[e]].confidence = graph.edges[kept++].confidence;
  // After pruning: a fragment held only by pruned loop closures is not placed.
  result.placed = placed_fragments(graph);
  result.optimise_seconds = seconds_since(start);
}

}  // namespace objscan::scene

namespace objscan::scene {

SceneRegistrationResult optimise_registrations(std::vector<Pose> nodes, std::vector<PairRegistration> pairs,
                                               const SceneRegistrationOptions& options) {
  options.check();
  const int n = static_cast<int>(nodes.size());
  for (const PairRegistration& p : pairs)
    require(p.source >= 0 && p.source < n && p.target >= 0 && p.target < n && p.source != p.target,
            "optimise_registrations: pair ({}, {}) for {} nodes", p.source, p.target, n);
  SceneRegistrationResult result;
  result.pairs = std::move(pairs);
  optimise_graph(std::move(nodes), result, options);
  return result;
}

}  // namespace objscan::scene
