// Self-consistency of a trajectory with its own scan, without ground truth:
// every frame fused at its pose into a TSDF, then every k-th frame's depth
// measured against that surface (the TSDF's distance at each back-projected
// point). A frame whose pose is off lies off the surface the other frames
// agree on; a drift shows as a doubled surface. It is what a wrong ground
// truth cannot hide behind: on 7-Scenes redkitchen (frames 0-499), whose
// ground truth came from KinectFusion, the ground-truth poses are less
// self-consistent than objscan's own (issue 19).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "objscan/core/trajectory.h"
#include "objscan/io/frame_source.h"
#include "objscan/tsdf/options.h"

namespace objscan::eval {

struct ConsistencyOptions {
  tsdf::TsdfOptions tsdf;     // the fusion (objscan integrate's defaults: 5.86 mm voxels)
  int every = 10;             // frames measured: every k-th frame that has a pose
  int pixel_step = 2;         // pixels measured: every n-th in x and in y
  double within_m = 0.005;    // the share of points nearer than this is reported
  // Distance to the fused surface as the TSDF gives it (trilinear |sdf|,
  // capped at sdf_trunc), or to the nearest vertex of its marching-cubes mesh
  // (the measure the issue 19 figures of 5.22 / 4.76 mm were taken with).
  bool to_mesh_vertices = false;

  // Throws InvalidArgument naming the field.
  void check() const;
};

// One measured frame.
struct FrameConsistency {
  std::int64_t index = 0;
  double median_m = 0.0;      // of its points' distances to the fused surface
  std::size_t points = 0;
};

struct Consistency {
  double median_m = 0.0;      // over all measured points: distance to the surface
  double p90_m = 0.0;         // (points outside the truncation band count as sdf_trunc)
  double within = 0.0;        // share of points within ConsistencyOptions::within_m
  std::size_t frames_fused = 0, frames_measured = 0, points = 0;
  std::vector<FrameConsistency> frames;  // in scan order: where a drift or a jump is
};

// Reads `source` twice (fusion, then measurement; FrameSource::reset) and
// pairs frames with `trajectory` by frame index. Throws InvalidArgument if
// no frame has a pose.
Consistency measure_consistency(io::FrameSource& source, const Trajectory& trajectory,
                                const ConsistencyOptions& options = {});

}  // namespace objscan::eval
