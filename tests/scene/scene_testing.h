// Helpers shared by the scene tests (on top of scene_fixtures.h).
#pragma once

#include <algorithm>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include "objscan/scene/scene_registration.h"
#include "scene_fixtures.h"

namespace objscan::scene::testing {

constexpr double kDeg = std::numbers::pi / 180.0;

inline SceneRegistrationOptions tabletop_options() {
  SceneRegistrationOptions o;
  o.voxel_size = 0.02;  // a 0.9 m tabletop: Open3D's 5 cm is for rooms
  return o;
}

inline const FragmentSet& fragment_set() {
  static const FragmentSet set = make_fragment_set();
  return set;
}

inline Pose gt_target_from_source(const FragmentSet& set, int s, int t) {
  return set.world_from_fragment_gt[t].inverse() * set.world_from_fragment_gt[s];
}

// Largest rotation (rad) / translation (m) error of the poses relative to fragment 0.
inline std::pair<double, double> max_errors(const std::vector<Pose>& nodes, const std::vector<Pose>& gt) {
  double r = 0, t = 0;
  for (std::size_t f = 0; f < gt.size(); ++f) {
    r = std::max(r, rotation_distance(relative_to_first(nodes, f), relative_to_first(gt, f)));
    t = std::max(t, translation_distance(relative_to_first(nodes, f), relative_to_first(gt, f)));
  }
  return {r, t};
}

inline std::vector<Pose> initial_poses(const FragmentSet& set) {
  std::vector<Pose> out;
  for (const auto& f : set.fragments) out.push_back(f.world_from_fragment);
  return out;
}

// Fragments 3, 4, 5 with the true poses, drift on the middle one.
inline std::vector<FragmentInput> three_fragments(std::vector<Pose>& gt) {
  const FragmentSet& set = fragment_set();
  std::vector<FragmentInput> fragments;
  gt.clear();
  for (int f : {3, 4, 5}) {
    fragments.push_back(set.fragments[f]);
    gt.push_back(set.world_from_fragment_gt[f]);
    fragments.back().world_from_fragment = gt.back();
  }
  std::mt19937_64 rng(3);
  fragments[1].world_from_fragment = fragments[1].world_from_fragment * random_motion(rng, 0.02, 0.02);
  return fragments;
}

}  // namespace objscan::scene::testing
