// Per-pixel preparation of a depth frame for integration (internal): the
// plane each pixel sees, so that a voxel's signed distance is one dot product
// whatever sub-pixel position it projects to.
//
// Per pixel: the plane m . p + e = 0 (camera frame) through the pixel's
// surface point P = d (a, b, 1), m the unit normal toward the camera (from
// differences of back-projected neighbours: central, or one-sided where a
// neighbour is across a depth edge) and e = -m . P > 0; a voxel at p then lies
// sdf = m . p + e in front of it (Bylow et al. 2013's point-to-plane
// distance, exact for planar surfaces). Without point-to-plane, or where no
// normal can be estimated, m = (0, 0, -1) and e = d: sdf = d - z, the
// projective distance of Open3D and KinectFusion.
//
// A pixel within a tile of a foreground contour (a pixel nearer by more than
// sdf_trunc) stores e negated: its ray grazes the contour, so its free-space
// updates get a low weight. Depth outside [depth_min, depth_max] stores e = NaN.
//
// The pixel's colour rides along, so that the integration kernel fetches all
// it needs of a pixel with one 16-byte load.
#pragma once

#include <cstdint>
#include <vector>

#include "objscan/core/camera.h"
#include "objscan/core/image.h"

namespace objscan::tsdf::detail {

inline constexpr int kContourTilePx = 4;  // contours reach one tile of this size around them

struct alignas(16) PixelPlane {
  float e;                 // plane offset, metres (negated near a contour; NaN: no depth)
  std::uint32_t normal;    // m, packed by math::pack_normal
  std::uint32_t rgbx = 0;  // colour as 0x00BBGGRR (0 without a colour image)
  std::uint32_t unused = 0;
};

// A colour as PixelPlane::rgbx.
inline std::uint32_t pack_rgbx(Rgb8 c) {
  return c.r | (static_cast<std::uint32_t>(c.g) << 8) | (static_cast<std::uint32_t>(c.b) << 16);
}

struct PixelPrepOptions {
  bool point_to_plane = true;  // estimate the planes (else the projective distance)
  bool flag_contours = true;   // flag pixels near foreground contours
  float sdf_trunc_m = 0.04f;   // depth step that makes a contour
  float depth_min_m = 0.1f;    // valid depth range
  float depth_max_m = 3.0f;
  bool use_avx2 = true;        // AVX2 where the CPU has it (bit-identical; false: the portable loop, for tests)
};

class PixelPrep {
 public:
  // Fills planes() (one per pixel, row-major, depth's stride) from the depth
  // and the colour (empty: rgbx = 0; else the depth's size); reuses buffers.
  void compute(const ImageF& depth_m, const ImageRgb8& color, const PinholeCamera& camera,
               const PixelPrepOptions& options);
  const std::vector<PixelPlane>& planes() const { return planes_; }
  std::size_t memory_bytes() const {
    return planes_.capacity() * sizeof(PixelPlane) + (tile_min_.capacity() + dilated_.capacity()) * sizeof(float);
  }

 private:
  void dilate_tiles(int tiles_x, int tiles_y);
  std::vector<PixelPlane> planes_;
  std::vector<float> tile_min_;  // per tile, the nearest contour depth (+inf: none)
  std::vector<float> dilated_;   // the same, minimum over the 3x3 tiles around
};

}  // namespace objscan::tsdf::detail
