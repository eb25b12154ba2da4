// The fragment pose graph of stages 3 and 4: nodes world_from_fragment,
// one edge per accepted pair (i = target t, j = source s, i_from_j =
// t_from_s, the pair's information; adjacent pairs trusted, the others
// uncertain), optimised by posegraph::global_optimization with Open3D's
// scene settings (tau = distance_factor x voxel, preference 5, prune 0.25).
#pragma once

#include <vector>

#include "objscan/core/se3.h"
#include "objscan/scene/scene_registration.h"

namespace objscan::scene {

// Fills result.graph and result.optimisation from result.pairs starting at
// `nodes`; marks each accepted pair's confidence and whether it was pruned.
void optimise_graph(std::vector<Pose> nodes, SceneRegistrationResult& result, const SceneRegistrationOptions& options);

// Time since `start` in seconds.
double seconds_since(long long start_ns);
long long now_ns();

}  // namespace objscan::scene
