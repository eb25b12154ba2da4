// Options of the high-fidelity pipeline (Choi, Zhou, Koltun, "Robust
// Reconstruction of Indoor Scenes", CVPR 2015; Open3D's reconstruction
// system, whose config defaults (initialize_config.py) they follow).
#pragma once

#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

#include "objscan/scene/scene_registration.h"
#include "objscan/tracking/tracker.h"

namespace objscan::hifi {

// Stage 1: fragments (Open3D make_fragments.py).
struct FragmentOptions {
  int frames_per_fragment = 100;  // frames per fragment, the border frame shared (Open3D n_frames_per_fragment)
  int keyframe_interval = 5;      // every k-th frame of a fragment is a keyframe (n_keyframes_per_n_frame)
  bool loop_closures = true;      // keyframe pairs by frame-to-frame odometry, uncertain edges
  // Line-process weight of the fragment graph, Open3D's
  // preference_loop_closure_odometry: mu = preference * distance^2 * mean information(5, 5).
  double preference_loop_closure = 0.1;
  double max_correspondence_distance_m = 0.07;  // tau of Choi 2015 sec. 5 (Open3D depth_diff_max)
  // A keyframe pair whose odometry moves more than this from the tracker's
  // relative pose is not a loop closure (a wrong basin, not drift).
  double max_loop_correction_m = 0.3;
  double max_loop_correction_deg = 20.0;
  // ICP agreement a loop pair needs (the tracker's validation.min_agreement
  // if higher). Stricter than tracking: a loop pair has no recent frames to
  // be compared with, and one wrong edge bends the whole fragment (at 0.70,
  // tests/hifi/lost_test's fragment was placed 50 cm off).
  double min_loop_agreement = 0.75;
  // Fragment clouds with more points are voxel-downsampled at cloud_voxel_m.
  std::size_t max_cloud_points = 250000;
  double cloud_voxel_m = 0.01;

  // Throws InvalidArgument naming the field.
  void check() const;
};

struct HifiOptions {
  tracking::TrackerOptions tracker;    // tracking inside fragments; its tsdf also fuses fragments and the final model
  FragmentOptions fragment;            // stage 1
  scene::SceneRegistrationOptions scene;  // stages 2-4 (layer scene)
  std::size_t max_frames = 0;          // read at most this many frames (0 = all)
  int threads = 0;                     // worker threads (0 = all cores)
  bool resume = true;                  // reuse the outputs of stages whose input and options match
  bool write_mesh = true;              // extract and write mesh.ply
  std::string version = "unknown";     // objscan's version, for the report

  // Throws InvalidArgument naming the field (nested options included).
  void check() const;
};

// Every option that changes stage 1's result (tracker, fragments, threads, max_frames).
nlohmann::json fragment_options_json(const HifiOptions& options);
// All of them (the scene stages' as scene::to_json), for report.json.
nlohmann::json options_json(const HifiOptions& options);

}  // namespace objscan::hifi
