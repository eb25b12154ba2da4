#include "objscan/hifi/options.h"

#include <cmath>

#include "objscan/core/error.h"
#include "objscan/pipeline/report.h"

namespace objscan::hifi {

namespace {

nlohmann::json matrix_json(const Pose& p) {
  nlohmann::json a = nlohmann::json::array();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) a.push_back(p.matrix()(r, c));
  return a;
}

}  // namespace

void FragmentOptions::check() const {
  require(frames_per_fragment >= 2, "hifi fragment frames_per_fragment must be >= 2, got {}", frames_per_fragment);
  require(keyframe_interval >= 1, "hifi fragment keyframe_interval must be >= 1, got {}", keyframe_interval);
  require(std::isfinite(preference_loop_closure) && preference_loop_closure > 0.0,
          "hifi fragment preference_loop_closure must be > 0, got {}", preference_loop_closure);
  require(std::isfinite(max_correspondence_distance_m) && max_correspondence_distance_m > 0.0,
          "hifi fragment max_correspondence_distance_m must be > 0, got {}", max_correspondence_distance_m);
  require(std::isfinite(max_loop_correction_m) && max_loop_correction_m > 0.0,
          "hifi fragment max_loop_correction_m must be > 0, got {}", max_loop_correction_m);
  require(std::isfinite(max_loop_correction_deg) && max_loop_correction_deg > 0.0,
          "hifi fragment max_loop_correction_deg must be > 0, got {}", max_loop_correction_deg);
  require(std::isfinite(min_loop_agreement) && min_loop_agreement >= 0.0 && min_loop_agreement <= 1.0,
          "hifi fragment min_loop_agreement must be in [0, 1], got {}", min_loop_agreement);
  require(max_cloud_points >= 1000, "hifi fragment max_cloud_points must be >= 1000, got {}", max_cloud_points);
  require(std::isfinite(cloud_voxel_m) && cloud_voxel_m > 0.0, "hifi fragment cloud_voxel_m must be > 0, got {}",
          cloud_voxel_m);
}

void HifiOptions::check() const {
  tracker.check();
  fragment.check();
  scene.check();
  require(threads >= 0, "hifi threads must be >= 0, got {}", threads);
}

nlohmann::json fragment_options_json(const HifiOptions& o) {
  pipeline::ReconstructOptions r;
  r.tracker = o.tracker;
  r.max_frames = o.max_frames;
  r.threads = o.threads;
  nlohmann::json j = pipeline::options_json(r);
  j.erase("prefetch");
  j.erase("anchor_to_ground_truth");
  j["injected_drift"] = matrix_json(o.tracker.injected_drift);
  const FragmentOptions& f = o.fragment;
  j["fragment"] = {{"frames_per_fragment", f.frames_per_fragment},
                   {"keyframe_interval", f.keyframe_interval},
                   {"loop_closures", f.loop_closures},
                   {"preference_loop_closure", f.preference_loop_closure},
                   {"max_correspondence_distance_m", f.max_correspondence_distance_m},
                   {"max_loop_correction_m", f.max_loop_correction_m},
                   {"max_loop_correction_deg", f.max_loop_correction_deg},
                   {"min_loop_agreement", f.min_loop_agreement},
                   {"max_cloud_points", f.max_cloud_points},
                   {"cloud_voxel_m", f.cloud_voxel_m}};
  return j;
}

nlohmann::json options_json(const HifiOptions& o) {
  nlohmann::json j = fragment_options_json(o);
  j["scene"] = scene::to_json(o.scene);
  j["resume"] = o.resume;
  j["write_mesh"] = o.write_mesh;
  return j;
}

}  // namespace objscan::hifi
