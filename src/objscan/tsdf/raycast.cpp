#include "objscan/tsdf/raycast.h"

#include <algorithm>
#include <cmath>

#include "objscan/core/parallel.h"
#include "objscan/tsdf/float_camera.h"
#include "objscan/tsdf/raycast_kernel.h"
#include "objscan/tsdf/volume.h"

namespace objscan::tsdf {

namespace {

detail::RayParams ray_params(const TsdfOptions& vo, const RaycastOptions& ro, const PinholeCamera& cam,
                             const Pose& world_from_camera) {
  detail::RayParams p;
  p.world_from_camera_r = world_from_camera.linear().cast<float>();
  p.camera_from_world_r = p.world_from_camera_r.transpose();
  p.inv_voxel = static_cast<float>(1.0 / vo.voxel_size_m);
  p.origin_vox = world_from_camera.translation().cast<float>() * p.inv_voxel;
  detail::set_float_intrinsics(cam, p);
  p.trunc_vox = static_cast<float>(vo.sdf_trunc_m / vo.voxel_size_m);
  p.free_block_min = static_cast<std::int16_t>(std::min(kTsdfScale, std::ceil(detail::kFreeBlockVox / p.trunc_vox * kTsdfScale)));
  p.depth_min_m = static_cast<float>(ro.depth_min_m);
  p.depth_max_m = static_cast<float>(ro.depth_max_m);
  return p;
}

void resize_maps(const PinholeCamera& cam, const RaycastOptions& o, RaycastMaps& m) {
  m.depth_m.resize(cam.width, cam.height);
  m.vertex_in_camera.resize(cam.width, cam.height);
  if (o.compute_normals) m.normal_in_camera.resize(cam.width, cam.height);
  if (o.compute_colors) m.color.resize(cam.width, cam.height);
}

std::uint8_t to_u8(float v) { return static_cast<std::uint8_t>(std::clamp(v + 0.5f, 0.0f, 255.0f)); }

void write_pixel(const detail::RayParams& p, const RaycastOptions& o, int x, int y, const detail::RayHit& hit,
                 RaycastMaps& maps) {
  maps.depth_m(x, y) = hit.depth_m;
  maps.vertex_in_camera(x, y) =
      Eigen::Vector3f((static_cast<float>(x) - p.cx) / p.fx, (static_cast<float>(y) - p.cy) / p.fy, 1.0f) * hit.depth_m;
  if (o.compute_normals) maps.normal_in_camera(x, y) = p.camera_from_world_r * hit.normal_in_world;
  if (o.compute_colors) maps.color(x, y) = Rgb8{to_u8(hit.rgb[0]), to_u8(hit.rgb[1]), to_u8(hit.rgb[2])};
}

}  // namespace

double hit_fraction(const RaycastMaps& maps) {
  if (maps.depth_m.empty()) return 0.0;
  std::size_t hits = 0;
  for (int y = 0; y < maps.depth_m.height(); ++y)
    for (int x = 0; x < maps.depth_m.width(); ++x) hits += maps.depth_m(x, y) > 0.0f;
  return static_cast<double>(hits) / static_cast<double>(maps.depth_m.size());
}

void TsdfVolume::raycast(const PinholeCamera& camera, const Pose& world_from_camera, RaycastMaps& maps,
                         const RaycastOptions& options) const {
  camera.check();
  options.check();
  require(world_from_camera.matrix().allFinite(), "raycast: world_from_camera is not finite");
  resize_maps(camera, options, maps);
  const detail::RayParams p = ray_params(options_, options, camera, world_from_camera);
  detail::bin_blocks(pool_, camera, world_from_camera.inverse(), static_cast<float>(options_.voxel_size_m),
                     p.depth_min_m, p.depth_max_m, p.free_block_min, maps.bins);
  const int tiles_x = (camera.width + detail::kTilePx - 1) / detail::kTilePx;
  const int tiles_y = (camera.height + detail::kTilePx - 1) / detail::kTilePx;
  // Tile by tile: neighbouring rays read the same blocks.
  parallel_for(0, static_cast<std::ptrdiff_t>(tiles_x) * tiles_y, [&](std::ptrdiff_t tile) {
    const auto t = static_cast<std::size_t>(tile);
    const detail::TileBlocks blocks{maps.bins.blocks.data() + maps.bins.offsets[t],
                                    maps.bins.blocks.data() + maps.bins.offsets[t + 1],
                                    maps.bins.footprints.data(),
                                    &pool_,
                                    maps.bins.tile_far[t],
                                    maps.bins.intervals.data() + 2 * std::size_t{maps.bins.interval_offsets[t]},
                                    maps.bins.intervals.data() + 2 * std::size_t{maps.bins.interval_offsets[t + 1]}};
    const int x0 = static_cast<int>(tile % tiles_x) * detail::kTilePx, y0 = static_cast<int>(tile / tiles_x) * detail::kTilePx;
    detail::VoxelReader reader(hash_, pool_, options.min_weight);
    for (int y = y0; y < std::min(y0 + detail::kTilePx, camera.height); ++y)
      for (int x = x0; x < std::min(x0 + detail::kTilePx, camera.width); ++x) {
        detail::RayHit hit;
        if (blocks.first != blocks.last)
          hit = detail::cast_ray(p, reader, blocks, static_cast<float>(x), static_cast<float>(y),
                                 options.compute_normals, options.compute_colors);
        write_pixel(p, options, x, y, hit, maps);
      }
  }, 4);
}

}  // namespace objscan::tsdf
