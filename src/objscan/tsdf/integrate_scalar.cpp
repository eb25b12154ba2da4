#include <cmath>

#include "objscan/tsdf/integrate_kernel.h"
#include "objscan/tsdf/voxel_math.h"

namespace objscan::tsdf::detail {

namespace {

// One voxel, camera-frame position (X, Y, Z): KinectFusion's per-voxel step.
inline void integrate_voxel(const IntegrateParams& p, float X, float Y, float Z, VoxelBlock& b, int i) {
  if (!(Z > p.depth_min_m)) return;
  const float inv_z = 1.0f / Z;
  const float u = p.fx * X * inv_z + p.cx, v = p.fy * Y * inv_z + p.cy;
  if (!(u >= -0.5f && v >= -0.5f && u < static_cast<float>(p.width) - 0.5f &&
        v < static_cast<float>(p.height) - 0.5f))
    return;
  const int pixel = math::nearest_pixel(v) * p.stride + math::nearest_pixel(u);
  const PixelPlane plane = p.planes[pixel];
  if (std::isnan(plane.e)) return;  // no depth
  const float e = std::abs(plane.e);
  const float sdf = math::plane_distance(math::unpack_normal(plane.normal, 0), math::unpack_normal(plane.normal, 1),
                                         math::unpack_normal(plane.normal, 2), e, X, Y, Z);
  if (!math::in_band(sdf, e, Z, p.trunc_m)) return;  // occluded
  const float obs = math::truncated_sdf(sdf, p.inv_trunc);
  const float w_obs = math::observation_weight(plane.e < 0.0f, obs, p.contour_weight, p.dropoff_slope, p.dropoff_min);
  const float w = b.weight[i];
  const float inv_total = 1.0f / (w + w_obs);
  const float mean = math::running_mean(tsdf_value(b.tsdf[i]), w, obs, w_obs, inv_total);
  b.tsdf[i] = quantize_tsdf(mean);
  b.weight[i] = math::accumulate_weight(w, w_obs, p.max_weight);
  if (!p.color) return;
  const std::uint32_t c = plane.rgbx;
  b.r[i] = math::blend_channel(b.r[i], w, static_cast<std::uint8_t>(c), w_obs, inv_total);
  b.g[i] = math::blend_channel(b.g[i], w, static_cast<std::uint8_t>(c >> 8), w_obs, inv_total);
  b.b[i] = math::blend_channel(b.b[i], w, static_cast<std::uint8_t>(c >> 16), w_obs, inv_total);
}

}  // namespace

std::int16_t integrate_block_scalar(const IntegrateParams& p, const int coords[3], VoxelBlock& block) {
  const float s = p.voxel_m * kBlockSide;
  const float ox = coords[0] * s, oy = coords[1] * s, oz = coords[2] * s;
  // Camera-frame position of voxel (0, 0, 0) and the steps along x, y, z.
  const float base[3] = {p.r[0] * ox + p.r[1] * oy + p.r[2] * oz + p.t[0],
                         p.r[3] * ox + p.r[4] * oy + p.r[5] * oz + p.t[1],
                         p.r[6] * ox + p.r[7] * oy + p.r[8] * oz + p.t[2]};
  const float v = p.voxel_m;
  for (int z = 0; z < kBlockSide; ++z) {
    for (int y = 0; y < kBlockSide; ++y) {
      const float fy = static_cast<float>(y) * v, fz = static_cast<float>(z) * v;
      const float rx = base[0] + p.r[1] * fy + p.r[2] * fz;
      const float ry = base[1] + p.r[4] * fy + p.r[5] * fz;
      const float rz = base[2] + p.r[7] * fy + p.r[8] * fz;
      for (int x = 0; x < kBlockSide; ++x) {
        const float fx = static_cast<float>(x) * v;
        integrate_voxel(p, rx + p.r[0] * fx, ry + p.r[3] * fx, rz + p.r[6] * fx, block, voxel_index(x, y, z));
      }
    }
  }
  return block.min_tsdf();
}

}  // namespace objscan::tsdf::detail
