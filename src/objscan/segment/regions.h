// Image regions and morphology on 0/1 masks (ImageU8, nonzero = set).
#pragma once

#include <cstddef>
#include <vector>

#include "objscan/core/image.h"

namespace objscan::segment {

// One connected region of a mask.
struct Region {
  std::size_t pixels = 0;
  bool at_border = false;  // within border_px of the image border
};

// Labels the 4-connected regions of `mask` (labels: -1 outside the mask,
// else the region's index, in order of first pixel in raster order), where
// two neighbours connect only if their depths differ by less than
// max(jump_min_m, jump_ratio * z). Depth 0 never connects.
std::vector<Region> label_regions(const ImageU8& mask, const ImageF& depth_m, double jump_min_m, double jump_ratio,
                                  int border_px, Image<int>& labels);

// Sets every pixel within Chebyshev distance r of a set pixel (a (2r+1)^2
// square), in two separable passes. out may not alias in.
void dilate(const ImageU8& in, int r, ImageU8& out);
// The complement's dilation: keeps pixels whose whole square is set.
void erode(const ImageU8& in, int r, ImageU8& out);

}  // namespace objscan::segment
