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

// Open3D's node initialisation: fragment 0 where the input puts it, then
// the adjacent registrations chained, world_from_t = world_from_s (t_from_s)^-1.
std::vector<Pose> chain_adjacent(const std::vector<FragmentInput>& fragments,
                                 const std::vector<PairRegistration>& pairs) {
  std::vector<Pose> nodes(fragments.size(), Pose::Identity());
  nodes[0] = fragments[0].world_from_fragment;
  std::vector<const PairRegistration*> adjacent(fragments.size(), nullptr);
  for (const PairRegistration& p : pairs)
    if (p.adjacent) adjacent[p.target] = &p;
  for (std::size_t t = 1; t < fragments.size(); ++t)
    nodes[t] = nodes[t - 1] * adjacent[t]->result.target_from_source.inverse();
  return nodes;
}

}  // namespace

SceneRegistrationResult register_fragments(const std::vector<FragmentInput>& fragments,
                                           const SceneRegistrationOptions& options) {
  options.check();
  SceneRegistrationResult result;
  if (fragments.empty()) return result;
  const auto list = pair_list(static_cast<int>(fragments.size()), options.max_pair_gap);
  bool need_features = false;
  for (const auto& [s, t] : list) need_features = need_features || t > s + 1;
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
    PairRegistration p = t == s + 1
                             ? register_adjacent(prepared[s], prepared[t], odometry, options)
                             : register_loop_closure(prepared[s], prepared[t], pair_seed(options.seed, s, t), options);
    p.source = s;
    p.target = t;
    p.seconds = seconds_since(pair_start);
    result.pairs[k] = std::move(p);
  });
  result.pairs_seconds = seconds_since(start);

  optimise_graph(chain_adjacent(fragments, result.pairs), result, options);
  return result;
}

}  // namespace objscan::scene
