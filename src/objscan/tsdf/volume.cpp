#include "objscan/tsdf/volume.h"

#include <chrono>
#include <cmath>

#include "objscan/core/parallel.h"
#include "objscan/tsdf/cpu_features.h"
#include "objscan/tsdf/integrate_kernel.h"
#include "objscan/tsdf/voxel_reader.h"
#include "objscan/tsdf/float_camera.h"

namespace objscan::tsdf {

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void check_frame(const RgbdFrame& frame, const PinholeCamera& camera, const Pose& world_from_camera) {
  camera.check();
  require(frame.depth_m.width() == camera.width && frame.depth_m.height() == camera.height,
          "tsdf: depth image is {}x{} but the camera is {}x{}", frame.depth_m.width(),
          frame.depth_m.height(), camera.width, camera.height);
  require(frame.color.empty() || (frame.color.width() == camera.width && frame.color.height() == camera.height),
          "tsdf: colour image is {}x{} but the depth image is {}x{}", frame.color.width(),
          frame.color.height(), camera.width, camera.height);
  require(world_from_camera.matrix().allFinite(), "tsdf: world_from_camera is not finite");
}

constexpr float kMinDropoffWeight = 0.01f;  // weight of an observation sdf_trunc behind the surface

}  // namespace

detail::IntegrateParams detail::make_integrate_params(const TsdfOptions& o, const PinholeCamera& cam,
                                                      const Pose& world_from_camera, const PixelPrep& prep,
                                                      bool color) {
  detail::IntegrateParams p;
  const Pose camera_from_world = world_from_camera.inverse();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) p.r[3 * r + c] = static_cast<float>(camera_from_world.linear()(r, c));
    p.t[r] = static_cast<float>(camera_from_world.translation()(r));
  }
  detail::set_float_intrinsics(cam, p);
  p.width = cam.width;
  p.height = cam.height;
  p.planes = prep.planes().data();
  p.stride = cam.width;
  p.color = color;
  p.contour_weight = o.contour_free_space_weight;
  // 1 at one voxel behind the surface (obs = -voxel / trunc), 0 at obs = -1.
  p.dropoff_slope = o.weight_dropoff ? static_cast<float>(1.0 / (1.0 - o.voxel_size_m / o.sdf_trunc_m)) : 0.0f;
  p.dropoff_min = o.weight_dropoff ? kMinDropoffWeight : 1.0f;
  p.voxel_m = static_cast<float>(o.voxel_size_m);
  p.trunc_m = static_cast<float>(o.sdf_trunc_m);
  p.inv_trunc = 1.0f / p.trunc_m;
  p.depth_min_m = static_cast<float>(o.depth_min_m);
  p.max_weight = o.max_weight;
  return p;
}

TsdfVolume::TsdfVolume(const TsdfOptions& options) : options_(options), hash_(options.initial_blocks) {
  options_.check();
  pool_.reserve(options_.initial_blocks);
}

IntegrateStats TsdfVolume::integrate(const RgbdFrame& frame, const PinholeCamera& camera,
                                     const Pose& world_from_camera) {
  check_frame(frame, camera, world_from_camera);
  IntegrateStats stats;
  auto t0 = std::chrono::steady_clock::now();
  stats.blocks_allocated = allocate_band(frame.depth_m, camera, world_from_camera);
  stats.blocks_touched = visible_.size();
  stats.allocate_ms = ms_since(t0);

  t0 = std::chrono::steady_clock::now();
  pixel_prep_.compute(frame.depth_m, frame.color, camera,
                      {options_.point_to_plane, options_.contour_free_space_weight < 1.0f,
                       static_cast<float>(options_.sdf_trunc_m), static_cast<float>(options_.depth_min_m),
                       static_cast<float>(options_.depth_max_m)});
  const detail::IntegrateParams params =
      detail::make_integrate_params(options_, camera, world_from_camera, pixel_prep_, !frame.color.empty());
  stats.prepare_ms = ms_since(t0);
  t0 = std::chrono::steady_clock::now();
  const bool simd = detail::cpu_has_avx2();
  parallel_for(0, static_cast<std::ptrdiff_t>(visible_.size()), [&](std::ptrdiff_t k) {
    const std::int32_t b = visible_[static_cast<std::size_t>(k)];
    const Eigen::Vector3i& c = pool_.coords(b);
    const int coords[3] = {c.x(), c.y(), c.z()};
    const std::size_t n = static_cast<std::size_t>(k) + 1;
    const VoxelBlock* next = n < visible_.size() ? &pool_.block(visible_[n]) : nullptr;
    pool_.set_min_tsdf(b, simd ? detail::integrate_block_avx2(params, coords, pool_.block(b), next)
                               : detail::integrate_block_scalar(params, coords, pool_.block(b)));
  }, 4);
  stats.integrate_ms = ms_since(t0);
  return stats;
}

std::optional<Voxel> TsdfVolume::voxel(const Eigen::Vector3i& g) const {
  const std::int32_t b = hash_.find(pack_block_key(g.x() >> kBlockShift, g.y() >> kBlockShift, g.z() >> kBlockShift));
  if (b < 0) return std::nullopt;
  const VoxelBlock& blk = pool_.block(b);
  const int i = voxel_index(g.x() & (kBlockSide - 1), g.y() & (kBlockSide - 1), g.z() & (kBlockSide - 1));
  const float tsdf = blk.tsdf[i] == kUnobserved ? 1.0f : tsdf_value(blk.tsdf[i]);
  return Voxel{tsdf * static_cast<float>(options_.sdf_trunc_m), blk.weight[i],
               Rgb8{blk.r[i], blk.g[i], blk.b[i]}};
}

std::optional<float> TsdfVolume::sdf_at(const Eigen::Vector3f& p_in_world) const {
  detail::VoxelReader reader(hash_, pool_);
  const Eigen::Vector3f p = p_in_world / static_cast<float>(options_.voxel_size_m);
  float f = 0.0f;
  if (!reader.trilinear(p, f)) return std::nullopt;
  return f * static_cast<float>(options_.sdf_trunc_m);
}

std::size_t TsdfVolume::memory_bytes() const {
  std::size_t work = new_keys_.capacity() * 8 + visible_.capacity() * 4 + stamps_.capacity() * 4 +
                     pixel_prep_.memory_bytes();
  for (const auto& v : chunk_keys_) work += v.capacity() * 8;
  for (const auto& v : chunk_new_) work += v.capacity() * 8;
  for (const auto& v : chunk_found_) work += v.capacity() * 4;
  return pool_.memory_bytes() + hash_.memory_bytes() + work;
}

void TsdfVolume::reset() {
  hash_.clear();
  pool_.clear();
  stamps_.clear();
  visible_.clear();
}

}  // namespace objscan::tsdf
