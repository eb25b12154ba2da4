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

// Where pixel (x, y) of a camera falls in a depth image taken from the same
// centre (raycast_near): the depth pixels whose centres lie in its square.
struct Footprint {
  float sx, sy, ox, oy;  // depth pixel coordinate of pixel x: sx x + ox (and y)
  int nx, ny;            // footprint size in depth pixels
  int width, height;     // the depth image's size

  Footprint(const PinholeCamera& cam, const PinholeCamera& depth_cam) {
    sx = static_cast<float>(depth_cam.fx / cam.fx);
    sy = static_cast<float>(depth_cam.fy / cam.fy);
    ox = static_cast<float>(depth_cam.cx - cam.cx * sx);
    oy = static_cast<float>(depth_cam.cy - cam.cy * sy);
    nx = std::max(1, static_cast<int>(std::lround(sx)));
    ny = std::max(1, static_cast<int>(std::lround(sy)));
    width = depth_cam.width;
    height = depth_cam.height;
  }
};

// The valid depths in pixel (x, y)'s footprint.
detail::FootprintDepths footprint_depths(const ImageF& depth, const Footprint& f, int x, int y, float lo, float hi) {
  const int x0 = std::max(0, static_cast<int>(std::floor(f.sx * static_cast<float>(x) + f.ox - 0.5f * f.sx + 0.5f)));
  const int y0 = std::max(0, static_cast<int>(std::floor(f.sy * static_cast<float>(y) + f.oy - 0.5f * f.sy + 0.5f)));
  const int x1 = std::min(f.width, x0 + f.nx), y1 = std::min(f.height, y0 + f.ny);
  detail::FootprintDepths r{1e30f, 0.0f, 0.0f};
  for (int yy = y0; yy < y1; ++yy) {
    const float* row = depth.row(yy);
    for (int xx = x0; xx < x1; ++xx) {
      const float d = row[xx];
      if (!(d >= lo && d <= hi)) continue;  // also rejects NaN
      r.dmin = std::min(r.dmin, d);
      r.dmax = std::max(r.dmax, d);
    }
  }
  if (r.dmax <= 0.0f) return {};
  const float c = depth(std::min(x0 + f.nx / 2, f.width - 1), std::min(y0 + f.ny / 2, f.height - 1));
  r.dmid = c >= lo && c <= hi ? c : r.dmin;
  return r;
}

// The depth range of the 8 neighbours' footprints of pixel (x, y) (dmax = 0: none saw anything).
detail::FootprintDepths neighbour_depths(const std::vector<detail::FootprintDepths>& fp, int w, int h, int x, int y) {
  detail::FootprintDepths r{1e30f, 0.0f, 0.0f};
  for (int yy = std::max(y - 1, 0); yy <= std::min(y + 1, h - 1); ++yy)
    for (int xx = std::max(x - 1, 0); xx <= std::min(x + 1, w - 1); ++xx) {
      const detail::FootprintDepths& n = fp[static_cast<std::size_t>(yy) * w + xx];
      if (n.dmax <= 0.0f) continue;
      r.dmin = std::min(r.dmin, n.dmin);
      r.dmax = std::max(r.dmax, n.dmax);
    }
  return r.dmax > 0.0f ? r : detail::FootprintDepths{};
}

// The checks and set-up both raycasts share (`what` names the caller in errors).
detail::RayParams begin_raycast(const char* what, const TsdfOptions& vo, const PinholeCamera& camera,
                                const Pose& world_from_camera, const RaycastOptions& options, RaycastMaps& maps) {
  camera.check();
  options.check();
  require(world_from_camera.matrix().allFinite(), "{}: world_from_camera is not finite", what);
  resize_maps(camera, options, maps);
  return ray_params(vo, options, camera, world_from_camera);
}

// Writes cast(tile, reader, x, y) at every pixel, tile by tile in parallel
// (neighbouring rays read the same blocks), one VoxelReader per tile.
template <typename Cast>
void trace_tiles(const PinholeCamera& camera, const BlockHash& hash, const BlockPool& pool, const detail::RayParams& p,
                 const RaycastOptions& options, RaycastMaps& maps, Cast&& cast) {
  const int tiles_x = (camera.width + detail::kTilePx - 1) / detail::kTilePx;
  const int tiles_y = (camera.height + detail::kTilePx - 1) / detail::kTilePx;
  parallel_for(0, static_cast<std::ptrdiff_t>(tiles_x) * tiles_y, [&](std::ptrdiff_t tile) {
    const int x0 = static_cast<int>(tile % tiles_x) * detail::kTilePx, y0 = static_cast<int>(tile / tiles_x) * detail::kTilePx;
    detail::VoxelReader reader(hash, pool, options.min_weight);
    for (int y = y0; y < std::min(y0 + detail::kTilePx, camera.height); ++y)
      for (int x = x0; x < std::min(x0 + detail::kTilePx, camera.width); ++x)
        write_pixel(p, options, x, y, cast(static_cast<std::size_t>(tile), reader, x, y), maps);
  }, 4);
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
  const detail::RayParams p = begin_raycast("raycast", options_, camera, world_from_camera, options, maps);
  detail::bin_blocks(pool_, camera, world_from_camera.inverse(), static_cast<float>(options_.voxel_size_m),
                     p.depth_min_m, p.depth_max_m, p.free_block_min, maps.bins);
  const detail::TileBins& bins = maps.bins;
  trace_tiles(camera, hash_, pool_, p, options, maps, [&](std::size_t t, detail::VoxelReader& reader, int x, int y) {
    const detail::TileBlocks blocks{bins.blocks.data() + bins.offsets[t],
                                    bins.blocks.data() + bins.offsets[t + 1],
                                    bins.footprints.data(),
                                    bins.tile_far[t],
                                    bins.intervals.data() + 2 * std::size_t{bins.interval_offsets[t]},
                                    bins.intervals.data() + 2 * std::size_t{bins.interval_offsets[t + 1]}};
    if (blocks.first == blocks.last) return detail::RayHit{};
    return detail::cast_ray(p, reader, blocks, static_cast<float>(x), static_cast<float>(y), options.compute_normals,
                            options.compute_colors);
  });
}

void TsdfVolume::raycast_near(const PinholeCamera& camera, const Pose& world_from_camera, const ImageF& depth_m,
                              const PinholeCamera& depth_camera, RaycastMaps& maps,
                              const RaycastOptions& options) const {
  depth_camera.check();
  require(depth_m.width() == depth_camera.width && depth_m.height() == depth_camera.height,
          "raycast_near: depth image is {}x{} but its camera is {}x{}", depth_m.width(), depth_m.height(),
          depth_camera.width, depth_camera.height);
  const detail::RayParams p = begin_raycast("raycast_near", options_, camera, world_from_camera, options, maps);
  const Footprint foot(camera, depth_camera);
  const float band = static_cast<float>(options_.sdf_trunc_m);
  const int w = camera.width, h = camera.height;
  maps.footprints.resize(static_cast<std::size_t>(w) * h);
  parallel_rows(h, [&](int y) {
    for (int x = 0; x < w; ++x)
      maps.footprints[static_cast<std::size_t>(y) * w + x] = footprint_depths(depth_m, foot, x, y, p.depth_min_m, p.depth_max_m);
  }, 4);
  trace_tiles(camera, hash_, pool_, p, options, maps, [&](std::size_t, detail::VoxelReader& reader, int x, int y) {
    const float u = static_cast<float>(x), v = static_cast<float>(y);
    const detail::FootprintDepths& f = maps.footprints[static_cast<std::size_t>(y) * w + x];
    if (f.dmax > 0.0f) {
      const detail::RayHit hit = detail::cast_ray_near(
          p, reader, {u, v, std::max(f.dmin - band, p.depth_min_m), std::min(f.dmax + band, p.depth_max_m), f.dmid},
          options.compute_normals, options.compute_colors);
      if (hit.depth_m > 0.0f) return hit;
      return detail::cast_ray_between(p, reader, u, v, p.depth_min_m, p.depth_max_m, options.compute_normals,
                                      options.compute_colors);
    }
    // Nothing seen here: the neighbours' range, extended by its own spread
    // (the depth may change by as much again over one more pixel, as on a
    // floor seen at a grazing angle).
    const detail::FootprintDepths n = neighbour_depths(maps.footprints, w, h, x, y);
    if (n.dmax <= 0.0f) return detail::RayHit{};
    const float spread = n.dmax - n.dmin + band;
    return detail::cast_ray_between(p, reader, u, v, std::max(n.dmin - spread, p.depth_min_m),
                                    std::min(n.dmax + spread, p.depth_max_m), options.compute_normals,
                                    options.compute_colors);
  });
}

}  // namespace objscan::tsdf
