// Coverage: how much of the reconstructed surface the scan saw from enough
// different directions to trust its shape (a surface seen from one side
// only is a guess about everything that side hides, and its colour is one
// view's). For evenly spaced poses of the trajectory, the sampled vertices
// each view sees (in the image and depth range, facing the camera, not
// behind nearer samples in a coarse z-buffer of the samples); a vertex's
// directions are distinct when at least min_separation_deg apart.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "objscan/core/camera.h"
#include "objscan/core/geometry.h"
#include "objscan/core/trajectory.h"

namespace objscan::inspect {

struct CoverageOptions {
  std::size_t max_views = 60;        // poses of the trajectory looked from (evenly spaced)
  double max_view_angle_deg = 75.0;  // a view sees a vertex whose normal is within this of the ray back to it
  double depth_min_m = 0.1;          // and within this depth range
  double depth_max_m = 3.0;
  int zbuffer_downscale = 8;            // the occlusion z-buffer is the image / this (80x60 for 640x480)
  double occlusion_tolerance_m = 0.02;  // a vertex this far behind the z-buffer's depth is hidden
  double min_separation_deg = 25.0;     // two views of a vertex are distinct directions when this far apart
  int min_directions = 3;               // "seen from enough directions"

  // Throws InvalidArgument naming the field.
  void check() const;
};

struct Coverage {
  std::size_t samples = 0;      // vertices looked at
  std::size_t views = 0;        // poses looked from
  std::size_t covered = 0;      // vertices seen from at least min_directions distinct directions
  std::size_t seen = 0;         // vertices seen by at least one view
  std::int64_t best_view = -1;  // the trajectory entry whose view sees most vertices (-1: none)
  std::size_t best_view_samples = 0;
  double share() const { return samples ? double(covered) / double(samples) : 0.0; }
};

// The sampled vertices one view sees (indices into `samples`).
std::vector<std::uint32_t> visible_samples(const TriangleMesh& mesh, std::span<const std::uint32_t> samples,
                                           const Pose& world_from_camera, const PinholeCamera& camera,
                                           const CoverageOptions& options);

// Needs normals; a mesh without them, or an empty trajectory, gives samples = 0.
Coverage measure_coverage(const TriangleMesh& mesh, std::span<const std::uint32_t> samples,
                          const Trajectory& trajectory, const PinholeCamera& camera,
                          const CoverageOptions& options = {});

}  // namespace objscan::inspect
