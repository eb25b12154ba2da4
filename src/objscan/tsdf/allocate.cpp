// Allocation of the blocks a frame's truncation band touches (voxel hashing,
// Niessner et al. 2013, sec. 4.1): every allocation_stride_px-th pixel's band
// [d - mu, d + mu] is sampled along its ray; each sample point stands for a
// cube of half-size h that covers the gap to the next sample along the ray
// and to the neighbouring sampled rays, and all blocks that cube overlaps are
// listed. Image chunks work in parallel on the read-only hash; new keys are
// then sorted and inserted serially, so block indices are deterministic.
#include <algorithm>
#include <atomic>
#include <cassert>
#include <cmath>

#include "objscan/core/parallel.h"
#include "objscan/tsdf/float_camera.h"
#include "objscan/tsdf/volume.h"

namespace objscan::tsdf {

namespace {

constexpr int kAllocChunks = 32;    // image chunks (fixed: results do not depend on threads)
constexpr int kDedupeSlots = 1024;  // direct-mapped cache of recently listed keys, per chunk

struct BandGeometry {
  Eigen::Matrix3f world_from_camera_r;
  Eigen::Vector3f camera_in_world;
  float fx, fy, cx, cy;
  float trunc_m, depth_min_m, depth_max_m;
  float inv_voxel, voxel_m;
  float lateral_px;  // half the gap between sampled rays, in pixels (with margin)
};

// Lists each key once per chunk as far as a small cache can tell.
class KeyLister {
 public:
  explicit KeyLister(std::vector<std::uint64_t>& out) : out_(out) {
    std::fill(std::begin(cache_), std::end(cache_), kEmptyKey);
  }
  void add(int x, int y, int z) {
    const std::uint64_t key = pack_block_key(x, y, z);
    std::uint64_t& slot = cache_[(key * 0x9E3779B97F4A7C15ull) >> 54];
    if (slot == key) return;
    slot = key;
    out_.push_back(key);
  }

 private:
  std::vector<std::uint64_t>& out_;
  std::uint64_t cache_[kDedupeSlots];
};

// The block holding the voxel nearest to p (p in voxel units).
inline int block_of(float p_vox) { return floor_to_int((p_vox + 0.5f) * 0.125f); }

// Lists the blocks of the cube of half-size h_vox (voxels) around p_vox.
inline void add_cube(const Eigen::Vector3f& p_vox, float h_vox, KeyLister& keys) {
  const int x0 = block_of(p_vox.x() - h_vox), x1 = block_of(p_vox.x() + h_vox);
  const int y0 = block_of(p_vox.y() - h_vox), y1 = block_of(p_vox.y() + h_vox);
  const int z0 = block_of(p_vox.z() - h_vox), z1 = block_of(p_vox.z() + h_vox);
  for (int z = z0; z <= z1; ++z)
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) keys.add(x, y, z);
}

// The band of pixel (u, v) with depth d.
void add_pixel_band(const BandGeometry& g, float u, float v, float d, KeyLister& keys) {
  const float near = std::max(d - g.trunc_m, g.depth_min_m), far = d + g.trunc_m;
  const Eigen::Vector3f ray = g.world_from_camera_r * Eigen::Vector3f((u - g.cx) / g.fx, (v - g.cy) / g.fy, 1.0f);
  const float ray_len = ray.norm();  // metres per metre of depth
  // The cube must reach halfway to the next sampled ray (at the far end) and
  // never be smaller than a voxel.
  const float h_m = std::max(g.lateral_px * far / std::min(g.fx, g.fy), g.voxel_m);
  const float span_m = (far - near) * ray_len;
  const int n = std::max(1, static_cast<int>(std::ceil(span_m / (2.0f * h_m))));
  const float dt = (far - near) / static_cast<float>(n);
  const float h_vox = h_m * g.inv_voxel;
  for (int k = 0; k < n; ++k) {
    const float t = near + (static_cast<float>(k) + 0.5f) * dt;
    add_cube((g.camera_in_world + t * ray) * g.inv_voxel, h_vox, keys);
  }
}

void list_chunk(const BandGeometry& g, const ImageF& depth, int stride, int row0, int row1,
                std::vector<std::uint64_t>& out) {
  out.clear();
  KeyLister keys(out);
  for (int sy = row0; sy < row1; ++sy) {
    const int y = sy * stride;
    const float* d = depth.row(y);
    for (int x = 0; x < depth.width(); x += stride) {
      if (!(d[x] >= g.depth_min_m && d[x] <= g.depth_max_m)) continue;  // also rejects NaN
      add_pixel_band(g, static_cast<float>(x), static_cast<float>(y), d[x], keys);
    }
  }
}

BandGeometry band_geometry(const TsdfOptions& o, const PinholeCamera& cam, const Pose& world_from_camera) {
  BandGeometry g;
  g.world_from_camera_r = world_from_camera.linear().cast<float>();
  g.camera_in_world = world_from_camera.translation().cast<float>();
  detail::set_float_intrinsics(cam, g);
  g.trunc_m = static_cast<float>(o.sdf_trunc_m);
  g.depth_min_m = static_cast<float>(o.depth_min_m);
  g.depth_max_m = static_cast<float>(o.depth_max_m);
  g.voxel_m = static_cast<float>(o.voxel_size_m);
  g.inv_voxel = 1.0f / g.voxel_m;
  // Every pixel is within stride / sqrt(2) pixels of a sampled one; 0.75 adds a margin.
  g.lateral_px = o.allocation_stride_px > 1 ? 0.75f * static_cast<float>(o.allocation_stride_px) : 0.0f;
  return g;
}

// Throws if the band could leave the range of packed block coordinates.
void check_reach(const TsdfOptions& o, const Pose& world_from_camera, const PinholeCamera& cam) {
  const double block_m = o.voxel_size_m * kBlockSide;
  const double corner_ray = std::hypot(std::max(cam.cx, cam.width - cam.cx) / cam.fx,
                                       std::max(cam.cy, cam.height - cam.cy) / cam.fy, 1.0);
  const double reach = world_from_camera.translation().cwiseAbs().maxCoeff() +
                       (o.depth_max_m + o.sdf_trunc_m) * corner_ray + block_m;
  require(std::isfinite(reach) && reach < (kBlockCoordMax - 2) * block_m,
          "tsdf: the camera at {:.1f} m from the origin sees beyond the volume's coordinate "
          "range (+-{:.0f} m at {} m voxels)",
          world_from_camera.translation().norm(), (kBlockCoordMax - 2) * block_m, o.voxel_size_m);
}

// Sorts the list of this frame's blocks (each once; exactly those stamped
// with `frame`): by a scan of the stamps where the pool is not much larger
// than the list. At 8k of 12k blocks (bench_tsdf BM_Integrate/0/0) std::sort
// took 0.3 of the 2 ms of allocation, the scan next to nothing.
void sort_visible(const std::vector<std::uint32_t>& stamps, std::uint32_t frame, std::vector<std::int32_t>& visible) {
  constexpr std::size_t kScanRatio = 16;  // pool / list below which the scan wins
  if (stamps.size() > kScanRatio * visible.size()) {
    std::sort(visible.begin(), visible.end());
    return;
  }
  std::size_t n = 0;
  for (std::size_t i = 0; i < stamps.size(); ++i)
    if (stamps[i] == frame) visible[n++] = static_cast<std::int32_t>(i);
  assert(n == visible.size());
}

}  // namespace

std::size_t TsdfVolume::allocate_band(const ImageF& depth, const PinholeCamera& cam,
                                      const Pose& world_from_camera) {
  check_reach(options_, world_from_camera, cam);
  const BandGeometry g = band_geometry(options_, cam, world_from_camera);
  const int stride = options_.allocation_stride_px;
  const int rows = (depth.height() + stride - 1) / stride;
  chunk_keys_.resize(kAllocChunks);
  chunk_new_.resize(kAllocChunks);
  chunk_found_.resize(kAllocChunks);
  const std::uint32_t frame = ++frame_counter_;
  if (stamps_.size() < pool_.size()) stamps_.resize(pool_.size(), 0);

  parallel_for(0, kAllocChunks, [&](std::ptrdiff_t c) {
    const int r0 = static_cast<int>(c * rows / kAllocChunks), r1 = static_cast<int>((c + 1) * rows / kAllocChunks);
    list_chunk(g, depth, stride, r0, r1, chunk_keys_[c]);
    auto& found = chunk_found_[c];
    auto& fresh = chunk_new_[c];
    found.clear();
    fresh.clear();
    // Either list may get every key; reserving keeps the steady state free of allocation.
    found.reserve(chunk_keys_[c].size());
    fresh.reserve(chunk_keys_[c].size());
    for (const std::uint64_t key : chunk_keys_[c]) {
      const std::int32_t i = hash_.find(key);
      if (i < 0) {
        fresh.push_back(key);
      } else if (std::atomic_ref<std::uint32_t>(stamps_[static_cast<std::size_t>(i)])
                     .exchange(frame, std::memory_order_relaxed) != frame) {
        found.push_back(i);
      }
    }
  });

  new_keys_.clear();
  visible_.clear();
  for (int c = 0; c < kAllocChunks; ++c) {
    new_keys_.insert(new_keys_.end(), chunk_new_[c].begin(), chunk_new_[c].end());
    visible_.insert(visible_.end(), chunk_found_[c].begin(), chunk_found_[c].end());
  }
  std::sort(new_keys_.begin(), new_keys_.end());
  new_keys_.erase(std::unique(new_keys_.begin(), new_keys_.end()), new_keys_.end());

  const std::size_t total = pool_.size() + new_keys_.size();
  if (options_.max_blocks != 0 && total > options_.max_blocks)
    throw CapacityError(fmt::format(
        "tsdf: this frame needs {} new blocks, {} in all, above max_blocks = {} ({:.0f} MB)",
        new_keys_.size(), total, options_.max_blocks,
        options_.max_blocks * sizeof(VoxelBlock) / 1e6));
  hash_.reserve(total);
  pool_.reserve(total);
  stamps_.resize(total, frame);
  for (const std::uint64_t key : new_keys_) {
    const Eigen::Vector3i coords(unpack_block_coord(key, 0), unpack_block_coord(key, 1),
                                 unpack_block_coord(key, 2));
    const std::int32_t i = pool_.allocate(coords);
    hash_.insert_new(key, i);
    visible_.push_back(i);
  }
  sort_visible(stamps_, frame, visible_);
  return new_keys_.size();
}

}  // namespace objscan::tsdf
