// Small per-pair rules of the scene registration (Open3D register_fragments):
// the pair's seed, the acceptance test of a loop closure, the distances.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>

#include "objscan/core/hash.h"
#include "objscan/core/se3.h"
#include "objscan/registration/types.h"

namespace objscan::scene {

// The seed of pair (s, t): depends only on the options' seed and (s, t), so
// the result of a pair does not depend on which thread runs it or when.
inline std::uint64_t pair_seed(std::uint64_t seed, int s, int t) {
  return mix64(mix64(seed) ^ (static_cast<std::uint64_t>(s) << 32 | static_cast<std::uint32_t>(t)));
}

// Open3D's loop-closure test: information(5, 5) counts the inlier
// correspondences (the z row of the point Jacobian is [0 0 0 0 0 1]), so the
// ratio is the overlap relative to the smaller cloud.
inline double information_ratio(const Matrix6d& information, std::size_t source_points, std::size_t target_points) {
  const std::size_t n = std::min(source_points, target_points);
  return n == 0 ? 0.0 : information(5, 5) / static_cast<double>(n);
}

// Why a loop closure fails the tests, or "" if it passes: a failed global
// registration (no inliers), then the information ratio, then the fitness.
inline std::string loop_closure_rejection(const registration::RegistrationResult& r, double ratio,
                                          double min_ratio, double min_fitness) {
  if (r.inliers == 0 || r.fitness <= 0.0) return "global registration found no alignment";
  if (ratio < min_ratio) return "information ratio " + std::to_string(ratio) + " < " + std::to_string(min_ratio);
  if (r.fitness < min_fitness) return "fitness " + std::to_string(r.fitness) + " < " + std::to_string(min_fitness);
  return {};
}

// t_from_s of the current pose estimates world_from_s, world_from_t.
inline Pose relative_pose(const Pose& world_from_s, const Pose& world_from_t) {
  return world_from_t.inverse() * world_from_s;
}

}  // namespace objscan::scene
