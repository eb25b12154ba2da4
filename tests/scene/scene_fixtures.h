// Synthetic fragments for the scene-registration tests and benchmark: the
// synth tabletop seen along a closed orbit, split into fragments of a few
// frames each; every fragment's cloud is the union of its frames' depth,
// unprojected at the ground-truth poses into the fragment's frame (its
// first camera), with colours and normals. The initial world_from_fragment
// carries a random drift per adjacent step, as chained odometry would.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "objscan/core/se3.h"
#include "objscan/registration/cloud_ops.h"
#include "objscan/registration/normals.h"
#include "objscan/scene/scene_registration.h"
#include "objscan/synth/path.h"
#include "objscan/synth/scenes.h"
#include "objscan/synth/sequence.h"

namespace objscan::scene::testing {

struct FragmentSetOptions {
  int fragments = 6;                 // around one closed orbit
  int frames_per_fragment = 4;       // rendered frames per fragment
  int frame_step = 3;                // path frames between them
  int path_frames_per_fragment = 10; // path frames per fragment (the orbit has fragments x this)
  double image_scale = 0.25;         // of the 640x480 Carmine: 160x120
  double depth_max_m = 1.6;          // drop farther depth (the floor runs to the horizon)
  double crop_radius_m = 0.55;       // keep points within this horizontal distance of the scene centre
  double cloud_voxel_m = 0.005;      // fragment clouds downsampled to this
  double drift_rotation_rad = 0.02;  // per adjacent step, random axis
  double drift_translation_m = 0.02; // per adjacent step, random direction
  bool noise = true;                 // Carmine noise model, else exact depth
  std::uint64_t seed = 7;
};

struct FragmentSet {
  std::vector<FragmentInput> fragments;  // with drifted initial poses
  std::vector<Pose> world_from_fragment_gt;
};

inline Pose random_motion(std::mt19937_64& rng, double angle, double dist) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Vector3d w(g(rng), g(rng), g(rng)), v(g(rng), g(rng), g(rng));
  Vector6d xi;
  xi << angle * w.normalized(), dist * v.normalized();
  return se3_exp(xi);
}

inline PointCloud fragment_cloud(const synth::SequenceRenderer& renderer, int first, const FragmentSetOptions& o,
                                 Pose* world_from_fragment) {
  PointCloud cloud;
  const PinholeCamera& cam = renderer.camera();
  const Eigen::Vector3d centre = renderer.scene().center();
  for (int k = 0; k < o.frames_per_fragment; ++k) {
    const RgbdFrame f = renderer.render(static_cast<std::size_t>(first + k * o.frame_step));
    if (k == 0) *world_from_fragment = *f.world_from_camera_gt;
    const Pose frag_from_cam = world_from_fragment->inverse() * *f.world_from_camera_gt;
    for (int y = 0; y < f.depth_m.height(); ++y)
      for (int x = 0; x < f.depth_m.width(); ++x) {
        const float z = f.depth_m(x, y);
        if (!(z > 0.0f) || z > o.depth_max_m) continue;
        const Eigen::Vector3d p = cam.unproject<double>(x, y, z);
        const Eigen::Vector3d w = *f.world_from_camera_gt * p;
        if ((w - centre).head<2>().norm() > o.crop_radius_m) continue;  // an object scan: the floor cropped
        cloud.points.push_back((frag_from_cam * p).cast<float>());
        cloud.colors.push_back(f.color(x, y));
      }
  }
  cloud = registration::voxel_downsample(cloud, o.cloud_voxel_m);
  registration::NormalOptions no;
  no.radius = 4.0 * o.cloud_voxel_m;
  no.orientation = registration::NormalOrientation::kTowardsViewpoint;
  registration::estimate_normals(cloud, no);
  return cloud;
}

inline FragmentSet make_fragment_set(const FragmentSetOptions& o = {}) {
  synth::PathOptions po;
  po.frames = static_cast<std::size_t>(o.fragments * o.path_frames_per_fragment);
  po.seed = o.seed;
  const PinholeCamera cam = PinholeCamera::primesense().scaled(o.image_scale);
  const synth::SequenceRenderer renderer(synth::make_scene("tabletop"), synth::make_path("orbit", po), cam,
                                         o.noise ? synth::NoiseOptions::carmine() : synth::NoiseOptions::none(), {},
                                         o.seed);
  FragmentSet set;
  set.fragments.resize(o.fragments);
  set.world_from_fragment_gt.resize(o.fragments);
  std::mt19937_64 rng(o.seed);
  for (int f = 0; f < o.fragments; ++f) {
    set.fragments[f].cloud =
        fragment_cloud(renderer, f * o.path_frames_per_fragment, o, &set.world_from_fragment_gt[f]);
    if (f == 0) {
      set.fragments[f].world_from_fragment = set.world_from_fragment_gt[0];
      continue;
    }
    // Chained odometry: the true step times a random error.
    const Pose step = set.world_from_fragment_gt[f - 1].inverse() * set.world_from_fragment_gt[f];
    set.fragments[f].world_from_fragment = set.fragments[f - 1].world_from_fragment * step *
                                           random_motion(rng, o.drift_rotation_rad, o.drift_translation_m);
  }
  return set;
}

// Pose of fragment f relative to fragment 0 (the gauge-free comparison).
inline Pose relative_to_first(const std::vector<Pose>& world_from_fragment, std::size_t f) {
  return world_from_fragment[0].inverse() * world_from_fragment[f];
}

}  // namespace objscan::scene::testing
