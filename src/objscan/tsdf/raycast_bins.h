// Per-raycast scratch (internal): the blocks that may hold surface, binned
// into image tiles nearest first (raycast_bins.cpp). Kept in RaycastMaps so
// that repeated raycasts allocate nothing.
#pragma once

#include <cstdint>
#include <vector>

#include "objscan/core/camera.h"
#include "objscan/core/se3.h"

namespace objscan::tsdf {
class BlockPool;
}

namespace objscan::tsdf::detail {

inline constexpr int kTilePx = 8;  // tiles of kTilePx x kTilePx pixels share one block list
// A block's box for the rays: its voxels within kFreeBlockVox of the surface
// (raycast_kernel.h), grown by this many voxels. One voxel holds every cell
// with such a corner, so every crossing; the second makes the cell a ray
// enters the box in free of them, so its first sample is in front of the
// surface.
inline constexpr float kNearBoxMarginVox = 2.0f;

struct BlockFootprint {
  std::int16_t tx0 = 0, tx1 = -1, ty0 = 0, ty1 = -1;  // tiles covered (inclusive)
  float zmin = 0.0f, zmax = 0.0f;  // depth range of the block's near-surface box, clipped to the ray range
  float u0 = 0.0f, u1 = 0.0f, v0 = 0.0f, v1 = 0.0f;  // pixel rectangle of its projection (centres at integers), grown by half a pixel
  float lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};  // the near-surface box, voxel units
  bool visible = false;
};

struct TileBins {
  std::vector<BlockFootprint> footprints;  // per block
  std::vector<std::uint32_t> offsets;      // tile t lists blocks[offsets[t], offsets[t + 1])
  std::vector<std::uint32_t> cursor;       // fill positions (scratch)
  std::vector<std::int32_t> blocks;        // block indices, per tile nearest first (by zmin)
  std::vector<std::uint64_t> sort_keys;    // (zmin bits, block index) per entry of blocks (scratch)
  std::vector<float> tile_far;             // per tile, the largest zmax of its blocks
  // Per tile, the union of its blocks' depth ranges as disjoint intervals
  // [z0, z1], nearest first: tile t has intervals [interval_offsets[t],
  // interval_offsets[t + 1]) of `intervals` (pairs z0, z1).
  std::vector<std::uint32_t> interval_offsets;
  std::vector<float> intervals;
};

// Lists the blocks with voxels whose tsdf is below surface_below (the
// stored value of kFreeBlockVox), seen from the pose.
void bin_blocks(const BlockPool& pool, const PinholeCamera& camera, const Pose& camera_from_world, float voxel_m,
                float depth_min_m, float depth_max_m, std::int16_t surface_below, TileBins& bins);

}  // namespace objscan::tsdf::detail
