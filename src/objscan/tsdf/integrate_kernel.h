// The integration kernel (internal): updates every voxel of one visible block
// from one frame (KinectFusion, Newcombe et al. 2011, sec. 3.3: project the
// voxel to its nearest pixel, take its distance from the plane that pixel
// sees (pixel_prep.h), fuse the truncated distance and the colour by weighted
// running means, Curless & Levoy 1996). Plain data in, so the same loop could
// run on a GPU.
#pragma once

#include <cstdint>
#include <vector>

#include "objscan/core/camera.h"
#include "objscan/core/image.h"
#include "objscan/core/se3.h"
#include "objscan/tsdf/block_pool.h"
#include "objscan/tsdf/options.h"
#include "objscan/tsdf/pixel_prep.h"

namespace objscan::tsdf::detail {

struct IntegrateParams {
  float r[9];  // camera_from_world rotation, row-major
  float t[3];  // camera_from_world translation
  float fx, fy, cx, cy;
  int width, height;                    // image size, pixels
  const PixelPlane* planes = nullptr;   // per pixel (pixel_prep.h), row-major, `stride` per row
  int stride = 0;
  bool color = false;                   // fuse the planes' colours too
  float contour_weight = 1.0f;          // observation weight of free space seen past a contour
  // Weight drop-off behind the surface: clamp((obs + 1) dropoff_slope, dropoff_min, 1)
  // for the normalised observation obs (voxel_math.h); 0 and 1 turn it off.
  float dropoff_slope = 0.0f, dropoff_min = 1.0f;
  float voxel_m, inv_trunc, trunc_m, depth_min_m, max_weight;
};

// The parameters for a frame: its pose and camera, its prepared pixels (and
// whether they hold colour), the volume's options.
IntegrateParams make_integrate_params(const TsdfOptions& options, const PinholeCamera& camera,
                                      const Pose& world_from_camera, const PixelPrep& prep, bool color);

// Portable scalar kernel. Returns the block's VoxelBlock::min_tsdf() after the update.
std::int16_t integrate_block_scalar(const IntegrateParams& p, const int coords[3], VoxelBlock& block);
// The same with AVX2 + FMA, 8 voxels of a row at once (integrate_avx2.cpp),
// bit-identical; only call where cpu_has_avx2() (cpu_features.h) is true.
// `next`, if given, is the block the caller will update next: its memory is
// prefetched.
std::int16_t integrate_block_avx2(const IntegrateParams& p, const int coords[3], VoxelBlock& block,
                                  const VoxelBlock* next = nullptr);

}  // namespace objscan::tsdf::detail
