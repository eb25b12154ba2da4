// Tile bins of the blocks that may hold surface (internal): each block's
// near-surface box (the box of its voxels within kFreeBlockVox of the
// surface, grown by kNearBoxMarginVox) is projected by its 8 corners, and the
// block is listed in every tile its projection covers, nearest first. A ray
// then finds the first box it enters with slab tests against its tile's list,
// instead of marching through empty space (InfiniTAM's rendering range,
// Kaehler et al. 2015, made exact per ray).
#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "objscan/tsdf/raycast_bins.h"

#include "objscan/core/parallel.h"
#include "objscan/tsdf/block_pool.h"
#include "objscan/tsdf/float_camera.h"

namespace objscan::tsdf::detail {

namespace {

struct Projector {
  Eigen::Matrix3f r;
  Eigen::Vector3f t;
  float fx, fy, cx, cy, width, height;
  float voxel_m, block_m, margin_m, depth_min_m, depth_max_m;
  std::int16_t surface_below;
  int tiles_x, tiles_y;
  Eigen::Vector3f sides[4];  // unit inward normals of the view frustum's side planes (through the camera centre)
};

// True if the sphere (camera frame) lies wholly outside the depth range or
// one side of the frustum: a test of 4 dot products that rejects most blocks
// before project_block's 8 corners.
bool sphere_out_of_view(const Projector& p, const Eigen::Vector3f& c, float radius) {
  if (c.z() + radius < p.depth_min_m || c.z() - radius > p.depth_max_m) return true;
  for (const Eigen::Vector3f& n : p.sides)
    if (n.dot(c) < -radius) return true;
  return false;
}

// Bit x of row (y, z)'s mask: voxel (x, y, z) is observed and its stored
// tsdf is below `below`. SSE2 (every x86-64) compares a row at once.
inline unsigned row_mask(const std::int16_t* row, std::int16_t below) {
#if defined(__SSE2__)
  const __m128i t = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row));
  const __m128i in = _mm_and_si128(_mm_cmplt_epi16(t, _mm_set1_epi16(below)),
                                   _mm_cmpgt_epi16(t, _mm_set1_epi16(kUnobserved)));
  return static_cast<unsigned>(_mm_movemask_epi8(_mm_packs_epi16(in, _mm_setzero_si128())));
#else
  unsigned m = 0;
  for (int x = 0; x < kBlockSide; ++x) m |= static_cast<unsigned>(row[x] != kUnobserved && row[x] < below) << x;
  return m;
#endif
}

// The voxels of the block within kFreeBlockVox of the surface (stored tsdf
// below surface_below): their index ranges lo..hi per axis; false if none.
bool near_voxels(const VoxelBlock& b, std::int16_t surface_below, int* lo, int* hi) {
  unsigned masks[3] = {0, 0, 0};  // x, y, z
  for (int z = 0; z < kBlockSide; ++z)
    for (int y = 0; y < kBlockSide; ++y) {
      const unsigned m = row_mask(b.tsdf + voxel_index(0, y, z), surface_below);
      masks[0] |= m;
      masks[1] |= static_cast<unsigned>(m != 0) << y;
      masks[2] |= static_cast<unsigned>(m != 0) << z;
    }
  if (masks[0] == 0) return false;
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::countr_zero(masks[a]);
    hi[a] = std::bit_width(masks[a]) - 1;
  }
  return true;
}

// The block's near-surface box, the tiles it covers and its depth range;
// false if it is out of view or the block has no voxel near the surface.
bool project_block(const Projector& p, const BlockPool& pool, std::int32_t b, BlockFootprint& out) {
  const Eigen::Vector3i& coords = pool.coords(b);
  // The bounding sphere of the block grown by the margin (which holds the
  // near-surface box): its centre, and half its diagonal (sqrt(3) / 2, rounded up).
  const Eigen::Vector3f lo_w = coords.cast<float>() * p.block_m - Eigen::Vector3f::Constant(p.margin_m);
  const float side = p.block_m + 2.0f * p.margin_m;
  if (sphere_out_of_view(p, p.r * (lo_w + Eigen::Vector3f::Constant(0.5f * side)) + p.t, 0.8661f * side)) return false;
  int lo[3], hi[3];
  if (!near_voxels(pool.block(b), p.surface_below, lo, hi)) return false;
  Eigen::Vector3f box_lo, box_size;
  for (int a = 0; a < 3; ++a) {
    out.lo[a] = static_cast<float>(coords[a] * kBlockSide + lo[a]) - kNearBoxMarginVox;
    out.hi[a] = static_cast<float>(coords[a] * kBlockSide + hi[a]) + kNearBoxMarginVox;
    box_lo[a] = out.lo[a] * p.voxel_m;
    box_size[a] = (out.hi[a] - out.lo[a]) * p.voxel_m;
  }
  const Eigen::Vector3f c0 = p.r * box_lo + p.t;
  float zmin = 1e30f, zmax = -1e30f, u0 = 1e30f, u1 = -1e30f, v0 = 1e30f, v1 = -1e30f;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3f c = c0 + p.r * Eigen::Vector3f(k & 1, (k >> 1) & 1, (k >> 2) & 1).cwiseProduct(box_size);
    zmin = std::min(zmin, c.z());
    zmax = std::max(zmax, c.z());
    if (c.z() > 1e-3f) {
      const float iz = 1.0f / c.z();
      u0 = std::min(u0, p.cx + p.fx * c.x() * iz);
      u1 = std::max(u1, p.cx + p.fx * c.x() * iz);
      v0 = std::min(v0, p.cy + p.fy * c.y() * iz);
      v1 = std::max(v1, p.cy + p.fy * c.y() * iz);
    }
  }
  if (zmax < p.depth_min_m || zmin > p.depth_max_m) return false;
  const bool behind = zmin <= 1e-3f;  // the box reaches behind the camera: it may cover any pixel
  if (behind) {
    u0 = v0 = 0.0f;
    u1 = p.width;
    v1 = p.height;
  }
  if (u1 < -0.5f || v1 < -0.5f || u0 > p.width - 0.5f || v0 > p.height - 0.5f) return false;
  out.tx0 = static_cast<std::int16_t>(std::clamp(static_cast<int>((u0 + 0.5f) / kTilePx), 0, p.tiles_x - 1));
  out.tx1 = static_cast<std::int16_t>(std::clamp(static_cast<int>((u1 + 0.5f) / kTilePx), 0, p.tiles_x - 1));
  out.ty0 = static_cast<std::int16_t>(std::clamp(static_cast<int>((v0 + 0.5f) / kTilePx), 0, p.tiles_y - 1));
  out.ty1 = static_cast<std::int16_t>(std::clamp(static_cast<int>((v1 + 0.5f) / kTilePx), 0, p.tiles_y - 1));
  // The pixel rectangle for the rays' quick test, with half a pixel to spare for rounding.
  out.u0 = behind ? -1e30f : u0 - 0.5f;
  out.u1 = behind ? 1e30f : u1 + 0.5f;
  out.v0 = behind ? -1e30f : v0 - 0.5f;
  out.v1 = behind ? 1e30f : v1 + 0.5f;
  out.zmin = std::max(zmin, p.depth_min_m);
  out.zmax = std::min(zmax, p.depth_max_m);
  return true;
}

Projector make_projector(const PinholeCamera& cam, const Pose& camera_from_world, float voxel_m, float depth_min_m,
                         float depth_max_m, std::int16_t surface_below) {
  Projector p;
  p.r = camera_from_world.linear().cast<float>();
  p.t = camera_from_world.translation().cast<float>();
  set_float_intrinsics(cam, p);
  p.width = static_cast<float>(cam.width);
  p.height = static_cast<float>(cam.height);
  p.voxel_m = voxel_m;
  p.surface_below = surface_below;
  p.block_m = voxel_m * kBlockSide;
  p.margin_m = kNearBoxMarginVox * voxel_m;
  p.depth_min_m = depth_min_m;
  p.depth_max_m = depth_max_m;
  p.tiles_x = (cam.width + kTilePx - 1) / kTilePx;
  p.tiles_y = (cam.height + kTilePx - 1) / kTilePx;
  // Pixels span u in [-0.5, width - 0.5]: u >= -0.5 is fx x + (cx + 0.5) z >= 0, and so on.
  p.sides[0] = Eigen::Vector3f(p.fx, 0.0f, p.cx + 0.5f).normalized();
  p.sides[1] = Eigen::Vector3f(-p.fx, 0.0f, p.width - 0.5f - p.cx).normalized();
  p.sides[2] = Eigen::Vector3f(0.0f, p.fy, p.cy + 0.5f).normalized();
  p.sides[3] = Eigen::Vector3f(0.0f, -p.fy, p.height - 0.5f - p.cy).normalized();
  return p;
}

// The order of a tile's blocks as one integer: zmin, then the block index
// (zmin >= 0, whose float bits order as unsigned integers; + 0.0f turns a
// -0 into +0), so the sort compares keys instead of loading footprints.
std::uint64_t depth_order_key(float zmin, std::int32_t block) {
  std::uint32_t bits;
  const float z = zmin + 0.0f;
  std::memcpy(&bits, &z, sizeof bits);
  return std::uint64_t{bits} << 32 | static_cast<std::uint32_t>(block);
}

template <typename Fn>
void for_tiles(const BlockFootprint& f, int tiles_x, Fn&& fn) {
  for (int ty = f.ty0; ty <= f.ty1; ++ty)
    for (int tx = f.tx0; tx <= f.tx1; ++tx) fn(static_cast<std::size_t>(ty) * tiles_x + tx);
}

}  // namespace

void bin_blocks(const BlockPool& pool, const PinholeCamera& cam, const Pose& camera_from_world, float voxel_m,
                float depth_min_m, float depth_max_m, std::int16_t surface_below, TileBins& bins) {
  const Projector p = make_projector(cam, camera_from_world, voxel_m, depth_min_m, depth_max_m, surface_below);
  const std::size_t tiles = static_cast<std::size_t>(p.tiles_x) * p.tiles_y;
  const auto n = static_cast<std::ptrdiff_t>(pool.size());
  bins.footprints.resize(pool.size());
  bins.offsets.assign(tiles + 1, 0u);
  parallel_for(0, n, [&](std::ptrdiff_t b) {
    BlockFootprint& f = bins.footprints[static_cast<std::size_t>(b)];
    f.visible = pool.min_tsdf(static_cast<std::int32_t>(b)) < surface_below &&
                project_block(p, pool, static_cast<std::int32_t>(b), f);
    if (f.visible)
      for_tiles(f, p.tiles_x, [&](std::size_t t) {
        std::atomic_ref<std::uint32_t>(bins.offsets[t + 1]).fetch_add(1, std::memory_order_relaxed);
      });
  }, 512);
  for (std::size_t t = 0; t < tiles; ++t) bins.offsets[t + 1] += bins.offsets[t];
  bins.cursor.assign(bins.offsets.begin(), bins.offsets.end() - 1);
  bins.blocks.resize(bins.offsets[tiles]);
  bins.sort_keys.resize(bins.offsets[tiles]);
  parallel_for(0, n, [&](std::ptrdiff_t b) {
    const BlockFootprint& f = bins.footprints[static_cast<std::size_t>(b)];
    if (!f.visible) return;
    const std::uint64_t key = depth_order_key(f.zmin, static_cast<std::int32_t>(b));
    for_tiles(f, p.tiles_x, [&](std::size_t t) {
      const std::uint32_t slot = std::atomic_ref<std::uint32_t>(bins.cursor[t]).fetch_add(1, std::memory_order_relaxed);
      bins.sort_keys[slot] = key;
    });
  }, 512);
  // Nearest first (ties by index: the order, and so the result, is deterministic).
  bins.tile_far.resize(tiles);
  bins.interval_offsets.assign(tiles + 1, 0u);
  parallel_for(0, static_cast<std::ptrdiff_t>(tiles), [&](std::ptrdiff_t t) {
    const std::uint32_t i0 = bins.offsets[t], i1 = bins.offsets[t + 1];
    std::sort(bins.sort_keys.begin() + i0, bins.sort_keys.begin() + i1);
    for (std::uint32_t i = i0; i < i1; ++i) bins.blocks[i] = static_cast<std::int32_t>(bins.sort_keys[i] & 0xffffffffu);
    const auto first = bins.blocks.begin() + i0, last = bins.blocks.begin() + i1;
    const auto& fp = bins.footprints;
    float far = 0.0f;
    std::uint32_t runs = 0;  // count the disjoint intervals of the sorted ranges
    for (auto it = first; it != last; ++it) {
      const BlockFootprint& f = fp[static_cast<std::size_t>(*it)];
      runs += it == first || f.zmin > far;
      far = std::max(far, f.zmax);
    }
    bins.tile_far[static_cast<std::size_t>(t)] = far;
    bins.interval_offsets[static_cast<std::size_t>(t) + 1] = runs;
  }, 16);
  for (std::size_t t = 0; t < tiles; ++t) bins.interval_offsets[t + 1] += bins.interval_offsets[t];
  bins.intervals.resize(2 * static_cast<std::size_t>(bins.interval_offsets[tiles]));
  parallel_for(0, static_cast<std::ptrdiff_t>(tiles), [&](std::ptrdiff_t t) {
    float* out = bins.intervals.data() + 2 * static_cast<std::size_t>(bins.interval_offsets[t]);
    for (std::uint32_t i = bins.offsets[t]; i < bins.offsets[t + 1]; ++i) {
      const BlockFootprint& f = bins.footprints[static_cast<std::size_t>(bins.blocks[i])];
      if (i == bins.offsets[t] || f.zmin > out[-1]) {
        *out++ = f.zmin;
        *out++ = f.zmax;
      } else {
        out[-1] = std::max(out[-1], f.zmax);
      }
    }
  }, 16);
}

}  // namespace objscan::tsdf::detail
