#include "objscan/segment/regions.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace objscan::segment {

namespace {

int find_root(std::vector<int>& parent, int i) {
  while (parent[static_cast<std::size_t>(i)] != i) {
    int& p = parent[static_cast<std::size_t>(i)];
    p = parent[static_cast<std::size_t>(p)];  // path halving
    i = p;
  }
  return i;
}

void unite(std::vector<int>& parent, int a, int b) {
  a = find_root(parent, a);
  b = find_root(parent, b);
  if (a == b) return;
  if (a > b) std::swap(a, b);
  parent[static_cast<std::size_t>(b)] = a;  // the smaller index is the root: raster order
}

// One pass of a 1-D running window "any set within r" along rows (or columns).
void dilate_rows(const ImageU8& in, int r, ImageU8& out) {
  const int w = in.width(), h = in.height();
  out.resize(w, h);
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* src = in.row(y);
    std::uint8_t* dst = out.row(y);
    int count = 0;
    for (int x = 0; x < std::min(r, w); ++x) count += src[x] != 0;
    for (int x = 0; x < w; ++x) {
      if (x + r < w) count += src[x + r] != 0;
      dst[x] = count > 0;
      if (x - r >= 0) count -= src[x - r] != 0;
    }
  }
}

void transpose(const ImageU8& in, ImageU8& out) {
  out.resize(in.height(), in.width());
  for (int y = 0; y < in.height(); ++y)
    for (int x = 0; x < in.width(); ++x) out(y, x) = in(x, y);
}

}  // namespace

std::vector<Region> label_regions(const ImageU8& mask, const ImageF& depth_m, double jump_min_m, double jump_ratio,
                                  int border_px, Image<int>& labels) {
  const int w = mask.width(), h = mask.height();
  labels.resize(w, h);
  std::vector<int> parent(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  const auto connects = [&](float a, float b) { return depth_connected(a, b, jump_min_m, jump_ratio); };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int i = y * w + x;
      parent[static_cast<std::size_t>(i)] = i;
      if (!mask(x, y)) continue;
      const float z = depth_m(x, y);
      if (x > 0 && mask(x - 1, y) && connects(z, depth_m(x - 1, y))) unite(parent, i, i - 1);
      if (y > 0 && mask(x, y - 1) && connects(z, depth_m(x, y - 1))) unite(parent, i, i - w);
    }
  std::vector<Region> regions;
  std::vector<int> index_of_root(parent.size(), -1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!mask(x, y)) {
        labels(x, y) = -1;
        continue;
      }
      const int root = find_root(parent, y * w + x);
      int& id = index_of_root[static_cast<std::size_t>(root)];
      if (id < 0) {
        id = static_cast<int>(regions.size());
        regions.emplace_back();
      }
      labels(x, y) = id;
      Region& r = regions[static_cast<std::size_t>(id)];
      ++r.pixels;
      if (x < border_px || y < border_px || x >= w - border_px || y >= h - border_px) r.at_border = true;
    }
  return regions;
}

void dilate(const ImageU8& in, int r, ImageU8& out) {
  if (r <= 0) {
    out = in;
    return;
  }
  ImageU8 a, b;
  dilate_rows(in, r, a);
  transpose(a, b);
  dilate_rows(b, r, a);
  transpose(a, out);
}

void erode(const ImageU8& in, int r, ImageU8& out) {
  ImageU8 inverse(in.width(), in.height());
  for (int y = 0; y < in.height(); ++y)
    for (int x = 0; x < in.width(); ++x) inverse(x, y) = in(x, y) == 0;
  ImageU8 grown;
  dilate(inverse, r, grown);
  out.resize(in.width(), in.height());
  for (int y = 0; y < in.height(); ++y)
    for (int x = 0; x < in.width(); ++x) out(x, y) = grown(x, y) == 0;
}

}  // namespace objscan::segment
