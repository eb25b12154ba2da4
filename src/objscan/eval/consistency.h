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
  // Depth noise of a structured-light sensor grows as sigma(z) = this * z^2
  // (Khoshelham & Elberink 2012: about 1.5e-3 / m for Kinect v1 and PrimeSense,
  // 1.5 mm at 1 m, 6 mm at 2 m); a point then counts as within when its
  // distance is at most max(within_m, noise_k * sigma(z)). 0: within_m alone.
  double noise_sigma_per_m = 0.0;
  double noise_k = 3.0;
  // Distance to the fused surface as the TSDF gives it (trilinear |sdf|,
  // capped at sdf_trunc), or to the nearest vertex of its marching-cubes mesh
  // (the measure the issue 19 figures of 5.22 / 4.76 mm were taken with).
  bool to_mesh_vertices = false;
  // Keep the measured frames' points from the fusion pass instead of reading
  // the scan a second time (decoding is most of the cost; the points of
  // every k-th frame at pixel_step stay in memory: ~0.9 MB per 640x480 frame
  // at pixel_step 2).
  bool decode_once = false;

  // Throws InvalidArgument naming the field.
  void check() const;
};

// One measured frame.
struct FrameConsistency {
  std::int64_t index = 0;
  double median_m = 0.0;      // of its points' distances to the fused surface
  double within = 0.0;        // share of its points within ConsistencyOptions::within_m (or the noise's tolerance)
  std::size_t points = 0;
};

struct Consistency {
  double median_m = 0.0;      // over all measured points: distance to the surface
  double p90_m = 0.0;         // (points outside the truncation band count as sdf_trunc)
  double within = 0.0;        // share of points within ConsistencyOptions::within_m (or the noise's tolerance)
  std::size_t frames_fused = 0, frames_measured = 0, points = 0;
  std::vector<FrameConsistency> frames;  // in scan order: where a drift or a jump is
};

// Reads `source` twice (fusion, then measurement; FrameSource::reset; once
// with decode_once) and
// pairs frames with `trajectory` by frame index. Throws InvalidArgument if
// no frame has a pose.
Consistency measure_consistency(io::FrameSource& source, const Trajectory& trajectory,
                                const ConsistencyOptions& options = {});

}  // namespace objscan::eval
