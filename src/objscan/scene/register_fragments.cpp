// Stages 2 and 3 (Open3D register_fragments.make_posegraph_for_scene and
// optimize_posegraph_for_scene; Choi, Zhou, Koltun 2015 sec. 3-4).
#include <cstddef>
#include <utility>
#include <vector>

#include "objscan/core/parallel.h"
#include "objscan/scene/graph.h"
#include "objscan/scene/pair_registration.h"
#include "objscan/scene/pair_rules.h"
#include "objscan/scene/preprocess.h"
#include "objscan/scene/scene_registration.h"

namespace objscan::scene {

namespace {

// Every pair s < t (with t - s <= max_pair_gap when that is > 0), in order.
std::vector<std::pair<int, int>> pair_list(int n, int max_gap) {
  std::vector<std::pair<int, int>> out;
  for (int s = 0; s < n; ++s)
    for (int t = s + 1; t < n; ++t)
      if (max_gap <= 0 || t - s <= max_gap) out.emplace_back(s, t);
  return out;
}

// The pair's other end if exactly one of its ends is placed, else -1.
int unplaced_end(const PairRegistration& p, const std::vector<bool>& placed) {
  if (placed[p.source] == placed[p.target]) return -1;
  return placed[p.source] ? p.target : p.source;
}

// The accepted pair that places a new fragment next: a trusted (chained)
// edge first, in order, so that a chained scan gives Open3D's node
// initialisation (fragment 0 where the input puts it, then the adjacent
// registrations chained, world_from_t = world_from_s (t_from_s)^-1); else
// the loop closure with the largest information(5, 5); nullptr if none.
const PairRegistration* next_edge(const std::vector<PairRegistration>& pairs, const std::vector<bool>& placed) {
  const PairRegistration* best = nullptr;
  for (const PairRegistration& p : pairs) {
    if (!p.accepted || unplaced_end(p, placed) < 0) continue;
    if (p.adjacent) return &p;
    if (!best || p.information(5, 5) > best->information(5, 5)) best = &p;
  }
  return best;
}

// Initial nodes: grown from fragment 0 along accepted edges (next_edge);
// a fragment no accepted edge reaches keeps the input's guess.
std::vector<Pose> initial_nodes(const std::vector<FragmentInput>& fragments,
                                const std::vector<PairRegistration>& pairs) {
  std::vector<Pose> nodes;
  for (const FragmentInput& f : fragments) nodes.push_back(f.world_from_fragment);
  std::vector<bool> placed(fragments.size(), false);
  placed[0] = true;
  while (const PairRegistration* p = next_edge(pairs, placed)) {
    const int s = p->source, t = p->target;
    const Pose& t_from_s = p->result.target_from_source;
    if (placed[s])
      nodes[t] = nodes[s] * t_from_s.inverse();
    else
      nodes[s] = nodes[t] * t_from_s;
    placed[s] = placed[t] = true;
  }
  return nodes;
}

}  // namespace

SceneRegistrationResult register_fragments(const std::vector<FragmentInput>& fragments,
                                           const SceneRegistrationOptions& options) {
  options.check();
  SceneRegistrationResult result;
  if (fragments.empty()) return result;
  const auto list = pair_list(static_cast<int>(fragments.size()), options.max_pair_gap);
  // (s, s+1) is a trusted odometry pair unless the border was lost.
  const auto chained = [&](int s, int t) { return t == s + 1 && fragments[t].chained_to_previous; };
  bool need_features = false;
  for (const auto& [s, t] : list) need_features = need_features || !chained(s, t);
  long long start = now_ns();
  const std::vector<PreparedCloud> prepared = prepare_fragments(fragments, options.voxel_size, need_features, options);
  result.preprocess_seconds = seconds_since(start);

  start = now_ns();
  result.pairs.resize(list.size());
  // Pairs in parallel, each into its own slot; every pair's result depends
  // only on its inputs and its own seed: deterministic for any thread count.
  parallel_for(0, static_cast<std::ptrdiff_t>(list.size()), [&](std::ptrdiff_t k) {
    const auto [s, t] = list[k];
    const long long pair_start = now_ns();
    const Pose odometry = relative_pose(fragments[s].world_from_fragment, fragments[t].world_from_fragment);
    PairRegistration p = chained(s, t)
                             ? register_adjacent(prepared[s], prepared[t], odometry, options)
                             : register_loop_closure(prepared[s], prepared[t], pair_seed(options.seed, s, t), options);
    p.source = s;
    p.target = t;
    p.across_lost_border = t == s + 1 && !p.adjacent;
    p.seconds = seconds_since(pair_start);
    result.pairs[k] = std::move(p);
  });
  result.pairs_seconds = seconds_since(start);

  optimise_graph(initial_nodes(fragments, result.pairs), result, options);
  return result;
}

}  // namespace objscan::scene
