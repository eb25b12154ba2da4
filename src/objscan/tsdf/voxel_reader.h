// Reading voxels by global coordinates (internal): a per-ray / per-task cache
// of the last block looked up, so that consecutive reads in one block cost no
// hash lookup, and trilinear interpolation over the 8 voxels of a cell that
// may straddle block borders. Only the tsdf array is read (kUnobserved marks
// unobserved voxels), and the weights only if min_weight > 0.
#pragma once

#include <cmath>
#include <cstdint>

#include <Eigen/Core>

#include "objscan/core/camera.h"
#include "objscan/tsdf/block_hash.h"
#include "objscan/tsdf/block_pool.h"
#include "objscan/tsdf/voxel_math.h"

namespace objscan::tsdf::detail {

class VoxelReader {
 public:
  VoxelReader(const BlockHash& hash, const BlockPool& pool, float min_weight = 0.0f)
      : hash_(hash), pool_(pool), min_weight_(min_weight) {}

  // The block at block coordinates, or null if not allocated; min_tsdf()
  // then gives its summary. Recent blocks come from a small direct-mapped
  // cache (rays of one tile keep visiting the same few blocks).
  const VoxelBlock* block(int bx, int by, int bz) {
    if (bx == bx_ && by == by_ && bz == bz_) return block_;
    bx_ = bx;
    by_ = by;
    bz_ = bz;
    const std::uint64_t key = pack_block_key(bx, by, bz);
    Cached& c = cache_[(static_cast<unsigned>(bx) * 73856093u ^ static_cast<unsigned>(by) * 19349663u ^
                        static_cast<unsigned>(bz) * 83492791u) % kCacheSlots];
    if (c.key != key) {
      const std::int32_t i = hash_.find(key);
      c = Cached{key, i < 0 ? nullptr : &pool_.block(i), i < 0 ? kNoSurface : pool_.min_tsdf(i)};
    }
    block_ = c.block;
    min_tsdf_ = c.min_tsdf;
    return block_;
  }
  std::int16_t min_tsdf() const { return min_tsdf_; }

  // The block holding global voxel (gx, gy, gz), and the voxel's index in it.
  const VoxelBlock* block_of_voxel(int gx, int gy, int gz, int& index) {
    index = voxel_index(gx & (kBlockSide - 1), gy & (kBlockSide - 1), gz & (kBlockSide - 1));
    return block(gx >> kBlockShift, gy >> kBlockShift, gz >> kBlockShift);
  }

  bool observed(const VoxelBlock& b, int i) const {
    return b.tsdf[i] != kUnobserved && (min_weight_ <= 0.0f || b.weight[i] > min_weight_);
  }

  // Loads the tsdf of the 8 voxels of the cell whose minimum corner is
  // global voxel (gx, gy, gz), corner c at offset (c & 1, c >> 1 & 1,
  // c >> 2 & 1). False if a corner is missing or unobserved. The last cell
  // loaded is kept: samples along a ray often fall in the same cell.
  bool load_cell(int gx, int gy, int gz, float* f) {
    if (gx != cell_[0] || gy != cell_[1] || gz != cell_[2]) {
      cell_[0] = gx;
      cell_[1] = gy;
      cell_[2] = gz;
      cell_ok_ = read_cell(gx, gy, gz, cell_f_);
    }
    if (!cell_ok_) return false;
    for (int c = 0; c < 8; ++c) f[c] = cell_f_[c];
    return true;
  }

  // As load_cell, and `blocks`/`index` receive where each corner lives.
  bool load_cell(int gx, int gy, int gz, float* f, const VoxelBlock** blocks, int* index) {
    if (!locate_cell(gx, gy, gz, blocks, index)) return false;
    for (int c = 0; c < 8; ++c) f[c] = tsdf_value(blocks[c]->tsdf[index[c]]);
    return true;
  }

  // Trilinear tsdf at p (in voxel units: global voxel i has its centre at i).
  bool trilinear(const Eigen::Vector3f& p, float& out) {
    const int x0 = floor_to_int(p.x()), y0 = floor_to_int(p.y()), z0 = floor_to_int(p.z());
    float f[8];
    if (!load_cell(x0, y0, z0, f)) return false;
    out = math::trilinear(f, p.x() - static_cast<float>(x0), p.y() - static_cast<float>(y0),
                          p.z() - static_cast<float>(z0));
    return true;
  }

 private:
  // The tsdf of the cell's 8 corners: one block and fixed offsets in the
  // usual case, locate_cell where the cell straddles block borders.
  bool read_cell(int gx, int gy, int gz, float* f) {
    constexpr int kMask = kBlockSide - 1;
    const int lx = gx & kMask, ly = gy & kMask, lz = gz & kMask;
    if (lx < kMask && ly < kMask && lz < kMask && min_weight_ <= 0.0f) {
      const VoxelBlock* b = block(gx >> kBlockShift, gy >> kBlockShift, gz >> kBlockShift);
      if (b == nullptr) return false;
      const std::int16_t* t = b->tsdf + voxel_index(lx, ly, lz);
      std::int16_t q[8];
      bool unobserved = false;
      for (int c = 0; c < 8; ++c) {
        q[c] = t[kCornerOffset[c]];
        unobserved |= q[c] == kUnobserved;
      }
      if (unobserved) return false;
      for (int c = 0; c < 8; ++c) f[c] = tsdf_value(q[c]);
      return true;
    }
    const VoxelBlock* blocks[8];
    int index[8];
    if (!locate_cell(gx, gy, gz, blocks, index)) return false;
    for (int c = 0; c < 8; ++c) f[c] = tsdf_value(blocks[c]->tsdf[index[c]]);
    return true;
  }

  // The blocks and voxel indices of the cell's 8 corners; false if a corner
  // is missing or unobserved.
  bool locate_cell(int gx, int gy, int gz, const VoxelBlock** blocks, int* index) {
    constexpr int kMask = kBlockSide - 1;
    const int lx = gx & kMask, ly = gy & kMask, lz = gz & kMask;
    const int bx = gx >> kBlockShift, by = gy >> kBlockShift, bz = gz >> kBlockShift;
    if (lx < kMask && ly < kMask && lz < kMask) {  // one block: the usual case
      const VoxelBlock* b = block(bx, by, bz);
      if (b == nullptr) return false;
      const int i0 = voxel_index(lx, ly, lz);
      bool unobserved = false;
      for (int c = 0; c < 8; ++c) {
        index[c] = i0 + kCornerOffset[c];
        blocks[c] = b;
        unobserved |= b->tsdf[index[c]] == kUnobserved;
      }
      return !unobserved && weights_ok(blocks, index);
    }
    // The cell straddles block borders: look up each of its 2, 4 or 8 blocks
    // once (block k at offset (k & 1, k >> 1 & 1, k >> 2 & 1) where the axis crosses).
    const int cross = (lx == kMask) | (ly == kMask) << 1 | (lz == kMask) << 2;
    const VoxelBlock* cell_blocks[8];
    for (int k = 0; k < 8; ++k) {
      if ((k & ~cross) != 0) continue;
      cell_blocks[k] = block(bx + (k & 1), by + ((k >> 1) & 1), bz + ((k >> 2) & 1));
      if (cell_blocks[k] == nullptr) return false;
    }
    const int ix[2] = {lx, (lx + 1) & kMask}, iy[2] = {ly, (ly + 1) & kMask}, iz[2] = {lz, (lz + 1) & kMask};
    bool unobserved = false;
    for (int c = 0; c < 8; ++c) {
      blocks[c] = cell_blocks[c & cross];
      index[c] = voxel_index(ix[c & 1], iy[(c >> 1) & 1], iz[c >> 2]);
      unobserved |= blocks[c]->tsdf[index[c]] == kUnobserved;
    }
    return !unobserved && weights_ok(blocks, index);
  }

  bool weights_ok(const VoxelBlock* const* blocks, const int* index) const {
    if (min_weight_ <= 0.0f) return true;
    for (int c = 0; c < 8; ++c)
      if (!(blocks[c]->weight[index[c]] > min_weight_)) return false;
    return true;
  }

  // Voxel index offsets of the corners of a cell within one block.
  static constexpr int kCornerOffset[8] = {0, 1, kBlockSide, kBlockSide + 1, kBlockSide * kBlockSide,
                                           kBlockSide * kBlockSide + 1, kBlockSide * kBlockSide + kBlockSide,
                                           kBlockSide * kBlockSide + kBlockSide + 1};

  const BlockHash& hash_;
  const BlockPool& pool_;
  float min_weight_;
  struct Cached {
    std::uint64_t key = kEmptyKey;
    const VoxelBlock* block = nullptr;
    std::int16_t min_tsdf = kNoSurface;
  };
  static constexpr unsigned kCacheSlots = 64;

  int bx_ = kBlockCoordMax + 1, by_ = 0, bz_ = 0;  // no block cached yet
  const VoxelBlock* block_ = nullptr;
  std::int16_t min_tsdf_ = kNoSurface;
  Cached cache_[kCacheSlots];
  int cell_[3] = {kBlockCoordMax * kBlockSide, 0, 0};  // the last cell loaded (none yet)
  bool cell_ok_ = false;
  float cell_f_[8] = {};
};

}  // namespace objscan::tsdf::detail
