// Image regions and morphology on 0/1 masks (ImageU8, nonzero = set).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "objscan/core/image.h"

namespace objscan::segment {

// One connected region of a mask.
struct Region {
  std::size_t pixels = 0;
  bool at_border = false;  // within border_px of the image border
};

// Whether two neighbouring depths (metres) belong to one surface: both
// valid and no jump of max(jump_min_m, jump_ratio * the nearer) between them.
inline bool depth_connected(float a, float b, double jump_min_m, double jump_ratio) {
  if (a <= 0.0f || b <= 0.0f) return false;
  const float limit = std::max(static_cast<float>(jump_min_m), static_cast<float>(jump_ratio) * std::min(a, b));
  return std::abs(a - b) < limit;
}

// Labels the 4-connected regions of `mask` (labels: -1 outside the mask,
// else the region's index, in order of first pixel in raster order), where
// two neighbours connect only if depth_connected.
std::vector<Region> label_regions(const ImageU8& mask, const ImageF& depth_m, double jump_min_m, double jump_ratio,
                                  int border_px, Image<int>& labels);

// Sets every pixel within Chebyshev distance r of a set pixel (a (2r+1)^2
// square), in two separable passes. out may not alias in.
void dilate(const ImageU8& in, int r, ImageU8& out);
// The complement's dilation: keeps pixels whose whole square is set.
void erode(const ImageU8& in, int r, ImageU8& out);

}  // namespace objscan::segment
