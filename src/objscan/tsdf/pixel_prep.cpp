#include "objscan/tsdf/pixel_prep.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "objscan/core/error.h"
#include "objscan/core/parallel.h"
#include "objscan/tsdf/cpu_features.h"
#include "objscan/tsdf/pixel_prep_kernel.h"
#include "objscan/tsdf/voxel_math.h"

namespace objscan::tsdf::detail {

namespace {

using math::valid_step;

// The plane through P = d (a, b, 1) with a packed normal: e from the
// quantised normal the kernels will use, so that the plane passes exactly
// through P (an error in m then scales with |p - P|, not |p|).
bool plane_through(std::uint32_t packed, float a, float b, float d, PixelPlane& out) {
  const float e = math::plane_offset(math::unpack_normal(packed, 0), math::unpack_normal(packed, 1),
                                     math::unpack_normal(packed, 2), a, b, d);
  if (!(e > 0.0f)) return false;
  out.e = e;
  out.normal = packed;
  return true;
}

// Pixel x of the row, and the nearest contour depth of its tile. Normals
// are estimated at pixels with even x and y; the other three of each 2x2
// reuse that normal where their depth agrees with it (else they estimate
// their own).
void prep_pixel(const PrepRow& r, int x) {
  const PixelPrepOptions& o = r.options;
  const std::uint32_t projective = math::pack_normal(0.0f, 0.0f, -1.0f);
  const float d0 = r.row[x];
  const std::uint32_t rgbx = r.color != nullptr ? pack_rgbx(r.color[x]) : 0u;
  if (!(d0 >= o.depth_min_m && d0 <= o.depth_max_m)) {
    r.out[x] = PixelPlane{std::numeric_limits<float>::quiet_NaN(), projective, rgbx};
    return;
  }
  r.out[x] = PixelPlane{d0, projective, rgbx};
  const float dl = x > 0 ? r.row[x - 1] : 0.0f, dr = x + 1 < r.width ? r.row[x + 1] : 0.0f;
  const float du = r.up ? r.up[x] : 0.0f, dd = r.down ? r.down[x] : 0.0f;
  if (o.flag_contours && math::is_contour(d0, dl, dr, du, dd, o.sdf_trunc_m)) {
    float& t = r.tile_min[x / kContourTilePx];
    t = std::min(t, d0);
  }
  if (!o.point_to_plane) return;
  const float a0 = (static_cast<float>(x) - r.cx) * r.ifx;
  const int xr = x & ~1;
  const bool is_ref = xr == x && (r.y & 1) == 0;
  if (!is_ref && r.ref_out[xr].normal != projective && valid_step(r.ref_row[xr], d0) &&
      plane_through(r.ref_out[xr].normal, a0, r.b0, d0, r.out[x]))
    return;
  float m[3];
  if (math::pixel_normal(dl, d0, dr, du, dd, a0, r.b0, r.ifx, r.ify, m))
    plane_through(math::pack_normal(m[0], m[1], m[2]), a0, r.b0, d0, r.out[x]);
}

// Pixels [x0, x1) (as prep_span_avx2 requires) with AVX2 where the CPU has
// it; returns the first pixel not done (x0 without AVX2).
int prep_span_fast([[maybe_unused]] const PrepRow& r, int x0, [[maybe_unused]] int x1) {
#if defined(OBJSCAN_TSDF_AVX2)
  if (r.options.use_avx2 && x1 > x0 && cpu_has_avx2()) {
    prep_span_avx2(r, x0, x1);
    return x1;
  }
#endif
  return x0;
}

// The planes of row y, and the nearest contour depth per tile of the row
// (tile_min must hold +inf for the tiles of this row's tile row); the
// interior with AVX2 where the CPU has it; the colour rides along.
void prep_row(const ImageF& depth, const ImageRgb8& color, const PinholeCamera& cam, const PixelPrepOptions& o,
              int y, PixelPlane* out, float* tile_min) {
  const int w = depth.width(), h = depth.height();
  PrepRow r;
  r.row = depth.row(y);
  r.up = y > 0 ? depth.row(y - 1) : nullptr;
  r.down = y + 1 < h ? depth.row(y + 1) : nullptr;
  r.ref_row = depth.row(y & ~1);
  r.ref_out = out - static_cast<std::ptrdiff_t>(y & 1) * w;
  r.out = out;
  r.color = color.empty() ? nullptr : color.row(y);
  r.tile_min = tile_min;
  r.y = y;
  r.width = w;
  r.ifx = 1.0f / static_cast<float>(cam.fx);
  r.ify = 1.0f / static_cast<float>(cam.fy);
  r.cx = static_cast<float>(cam.cx);
  r.b0 = (static_cast<float>(y) - static_cast<float>(cam.cy)) * r.ify;
  r.options = o;
  // The interior, 8-pixel aligned, where every pixel has both x neighbours.
  constexpr int kLanes = 8;
  const int v0 = std::min(kLanes, w), v1 = std::max(v0, (w - 1) / kLanes * kLanes);
  for (int x = 0; x < v0; ++x) prep_pixel(r, x);
  for (int x = prep_span_fast(r, v0, v1); x < w; ++x) prep_pixel(r, x);
}

}  // namespace

void PixelPrep::dilate_tiles(int tx, int ty) {
  dilated_.assign(tile_min_.size(), std::numeric_limits<float>::infinity());
  for (int y = 0; y < ty; ++y)
    for (int x = 0; x < tx; ++x) {
      float m = std::numeric_limits<float>::infinity();
      for (int dy = std::max(y - 1, 0); dy <= std::min(y + 1, ty - 1); ++dy)
        for (int dx = std::max(x - 1, 0); dx <= std::min(x + 1, tx - 1); ++dx)
          m = std::min(m, tile_min_[static_cast<std::size_t>(dy) * tx + dx]);
      dilated_[static_cast<std::size_t>(y) * tx + x] = m;
    }
}

void PixelPrep::compute(const ImageF& depth, const ImageRgb8& color, const PinholeCamera& cam,
                        const PixelPrepOptions& o) {
  require(color.empty() || (color.width() == depth.width() && color.height() == depth.height()),
          "tsdf: colour image is {}x{} but the depth image is {}x{}", color.width(), color.height(), depth.width(),
          depth.height());
  planes_.resize(depth.size());
  const int tx = (depth.width() + kContourTilePx - 1) / kContourTilePx;
  const int ty = (depth.height() + kContourTilePx - 1) / kContourTilePx;
  tile_min_.assign(static_cast<std::size_t>(tx) * ty, std::numeric_limits<float>::infinity());
  // Tile rows in parallel: each task owns its tiles' minima.
  parallel_for(0, ty, [&](std::ptrdiff_t t) {
    const int y1 = std::min(static_cast<int>(t + 1) * kContourTilePx, depth.height());
    for (int y = static_cast<int>(t) * kContourTilePx; y < y1; ++y)
      prep_row(depth, color, cam, o, y, planes_.data() + static_cast<std::size_t>(y) * depth.width(),
               tile_min_.data() + t * tx);
  }, 4);
  if (!o.flag_contours) return;
  dilate_tiles(tx, ty);
  parallel_rows(depth.height(), [&](int y) {
    const float* d = depth.row(y);
    PixelPlane* f = planes_.data() + static_cast<std::size_t>(y) * depth.width();
    const float* near = dilated_.data() + static_cast<std::size_t>(y / kContourTilePx) * tx;
    for (int x = 0; x < depth.width(); ++x)
      if (near[x / kContourTilePx] < d[x] - o.sdf_trunc_m) f[x].e = -f[x].e;
  }, 16);
}

}  // namespace objscan::tsdf::detail
