// One row of PixelPrep::compute (internal), as its two paths see it: the
// portable per-pixel loop (pixel_prep.cpp) and the AVX2 one, 8 pixels at
// once (pixel_prep_avx2.cpp). Both use voxel_math.h's pixel_normal and
// plane_offset and give bit-identical planes.
#pragma once

#include "objscan/tsdf/pixel_prep.h"

namespace objscan::tsdf::detail {

struct PrepRow {
  const float* row = nullptr;   // depth row y
  const float* up = nullptr;    // rows y - 1 and y + 1 (null outside the image)
  const float* down = nullptr;
  const float* ref_row = nullptr;         // depth row y & ~1, where each 2x2's shared normal is estimated
  const PixelPlane* ref_out = nullptr;    // its planes (this row's own when y is even)
  PixelPlane* out = nullptr;              // row y's planes
  const Rgb8* color = nullptr;            // row y's colour (null: none, rgbx = 0)
  float* tile_min = nullptr;              // per contour tile of the row, the nearest contour depth
  int y = 0, width = 0;
  float ifx = 0, ify = 0, cx = 0;  // 1 / fx, 1 / fy, and the principal point's x
  float b0 = 0;                    // the row's normalised image coordinate (y - cy) / fy
  PixelPrepOptions options;
};

// Pixels [x0, x1) of the row with AVX2 (only call where cpu_has_avx2()):
// x0 and x1 multiples of 8, x0 >= 8 and x1 < width (each pixel's left and
// right neighbours exist).
void prep_span_avx2(const PrepRow& r, int x0, int x1);

}  // namespace objscan::tsdf::detail
