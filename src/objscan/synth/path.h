// Camera paths by name, as world_from_camera trajectories at a fixed rate.
// Camera axes: x right, y down, z forward (core/camera.h); world z up.
//
//   orbit  the paper's stationary scan: the operator walks around the object
//          at distance_m (+- distance_variation_m), looking at the target,
//          the height going up and down (height_m +- height_variation_m),
//          with hand jitter. speed = loops over the frames; with speed = 1
//          (the default) it is one full loop, and frame N would be frame 0:
//          the orbit closes on itself.
//   fast   the orbit with an angular speed growing linearly along the path,
//          from the orbit's to fast_growth times it (20x by default: from
//          about 1.2 to 24 degrees per frame at 300 frames): tracking must
//          break somewhere along it.
//   object the orbit about the hanging object of make_scene("object"),
//          looking up at it from below (height_m and distance_m as orbit):
//          an object scan where the object is all the depth there is.
//   wall   facing the wall of make_scene("wall") (the plane y = target.y,
//          facing -y) from distance_m, translating along it (x) back and
//          forth over sweep_m, speed sweeps over the frames.
//   floor  looking straight down at the floor (z = target.z) from height
//          distance_m, moving in-plane on a circle of diameter sweep_m,
//          speed circles over the frames, the heading swaying.
//
// The base motions are smooth (C-infinity) functions of time. Jitter is a sum
// of sinusoids at random frequencies in [jitter_min_hz, jitter_max_hz],
// snapped to whole periods over the path (so a closed orbit stays closed),
// with random phases: smooth too, but fast. Deterministic for a seed.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "objscan/core/trajectory.h"

namespace objscan::synth {

struct PathOptions {
  std::size_t frames = 300;            // number of poses
  double fps = 30.0;                   // frame rate: timestamp_s = index / fps
  double speed = 1.0;                  // loops (orbit, fast) or sweeps (wall, floor) over the frames
  std::uint64_t seed = 1;              // phases of the variations and of the jitter
  double distance_m = 1.0;             // orbit radius / distance to the wall / height above the floor
  double distance_variation_m = 0.2;   // amplitude of the smooth change of distance_m
  double height_m = 0.9;               // orbit, fast: camera height above the floor (z)
  double height_variation_m = 0.25;    // amplitude of the smooth up-and-down motion
  double sweep_m = 1.2;                // wall, floor: extent of the in-plane motion
  double sway_rad = 0.1;               // wall, floor: amplitude of the smooth heading/tilt change
  double jitter_translation_m = 0.002; // hand jitter: standard deviation per axis, metres
  double jitter_rotation_rad = 0.003;  // hand jitter: standard deviation per axis, radians
  double jitter_min_hz = 1.0;          // lowest jitter frequency
  double jitter_max_hz = 4.0;          // highest jitter frequency
  double fast_growth = 20.0;           // fast: angular speed at the end over that at the start
  std::optional<Eigen::Vector3d> target;  // looked at / moved about; default: the centre of the
                                          // path's scene (orbit, fast: tabletop; wall; floor)

  // Throws InvalidArgument for unusable values (no frames, non-positive
  // rate or distances, variations as large as what they vary, ...).
  void check() const;
};

// The path of that name; throws InvalidArgument listing the known names.
Trajectory make_path(const std::string& name, const PathOptions& options = {});
// The known path names.
std::vector<std::string> path_names();
// The scene a path is made for ("orbit", "fast" -> "tabletop"; "object"; "wall"; "floor").
std::string scene_for_path(const std::string& name);

// The camera pose at eye, looking at target, with world +z up in the image
// (camera -y); eye - target must not be vertical.
Pose look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target);

}  // namespace objscan::synth
