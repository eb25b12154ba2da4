// Raycast internals: the per-ray march (raycast_march.cpp), which starts at
// the first surface block the ray enters, found from the tile bins
// (raycast_bins.h) instead of marching from the camera.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "objscan/core/camera.h"
#include "objscan/core/se3.h"
#include "objscan/tsdf/block_pool.h"
#include "objscan/tsdf/raycast_bins.h"
#include "objscan/tsdf/voxel_reader.h"

namespace objscan::tsdf::detail {


// A block whose min_tsdf x trunc_vox is at least this many voxels holds only
// free space: rays skip it whole.
inline constexpr float kFreeBlockVox = 1.5f;

struct RayParams {
  Eigen::Matrix3f world_from_camera_r;
  Eigen::Matrix3f camera_from_world_r;
  Eigen::Vector3f origin_vox;  // camera centre in voxel units
  float fx, fy, cx, cy;
  float inv_voxel, trunc_vox;
  std::int16_t free_block_min;  // blocks with min_tsdf >= this are skipped
  float depth_min_m, depth_max_m;
};

// What one ray found.
struct RayHit {
  float depth_m = 0.0f;    // 0 = nothing
  Eigen::Vector3f normal_in_world = Eigen::Vector3f::Zero();
  float rgb[3] = {0, 0, 0};
};

// The tile's blocks (block indices, nearest first) as the ray sees them.
struct TileBlocks {
  const std::int32_t* first;
  const std::int32_t* last;
  const BlockFootprint* footprints;
  float far;  // the tile's largest block depth
  const float* intervals;      // the tile's disjoint depth intervals (z0, z1 pairs), nearest first
  const float* intervals_end;
};

// Marches the ray of pixel (u, v) from the first block of the tile it enters
// to the first + to - zero crossing.
RayHit cast_ray(const RayParams& p, VoxelReader& reader, const TileBlocks& tile, float u, float v,
                bool want_normal, bool want_color);

// Marches the ray of pixel (u, v) over depths [t0, t1] only, finding blocks
// through the hash (no bins): the first + to - crossing there.
RayHit cast_ray_between(const RayParams& p, VoxelReader& reader, float u, float v, float t0, float t1,
                        bool want_normal, bool want_color);

// A ray to search near a known depth: its pixel, the depths to search and
// where the surface probably is.
struct RayBand {
  float u, v;
  float t0, t1;
  float t_guess;
};

// cast_ray_between over [t0, t1], starting in fine mode just short of
// t_guess where the field there is positive (in front of the surface, the
// usual case): a couple of trilinear samples instead of the march from t0.
RayHit cast_ray_near(const RayParams& p, VoxelReader& reader, const RayBand& band, bool want_normal,
                     bool want_color);

}  // namespace objscan::tsdf::detail
