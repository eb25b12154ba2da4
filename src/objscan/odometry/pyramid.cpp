// Pyramid construction (pyramid.h).
#include "objscan/odometry/pyramid.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "objscan/core/parallel.h"

namespace objscan::odometry {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();

// Output pixel x of downsample_depth from its 2x2 block in rows r0, r1.
inline float depth_of_block(const float* r0, const float* r1, int x, float ratio, float lo, float hi) {
  // Out of [lo, hi] (NaN too) -> +inf, so the nearest valid sample is the minimum.
  float d[4] = {r0[2 * x], r0[2 * x + 1], r1[2 * x], r1[2 * x + 1]};
  for (float& di : d) di = (di >= lo && di <= hi) ? di : kInf;
  const float nearest = std::min(std::min(d[0], d[1]), std::min(d[2], d[3]));
  const float limit = nearest * (1.0f + ratio);
  float sum = 0.0f, n = 0.0f;
  for (float di : d) {
    const bool use = di <= limit && di < kInf;
    sum += use ? di : 0.0f;
    n += use ? 1.0f : 0.0f;
  }
  return n > 0.0f ? sum / n : 0.0f;
}

}  // namespace

void downsample_depth(const ImageF& fine, double discontinuity_ratio, ImageF& out, float lo, float hi) {
  const int w = fine.width() / 2, h = fine.height() / 2;
  out.resize(w, h);
  const float ratio = static_cast<float>(discontinuity_ratio);
  parallel_rows(h, [&](int y) {
    const float* r0 = fine.row(2 * y);
    const float* r1 = fine.row(2 * y + 1);
    float* o = out.row(y);
    for_each_in_runs<8>(w, [&](int x) { o[x] = depth_of_block(r0, r1, x, ratio, lo, hi); });
  });
}

void downsample_intensity(const ImageF& fine, ImageF& scratch, ImageF& out) {
  // [1 3 3 1] / 8 over fine samples 2x-1 .. 2x+2 (clamped at the borders):
  // centred on 2x + 0.5, the centre of the 2x2 block of output pixel x.
  const int fw = fine.width(), fh = fine.height();
  const int w = fw / 2, h = fh / 2;
  scratch.resize(w, fh);
  out.resize(w, h);
  auto tap = [](float a, float b, float c, float d) { return (a + 3.0f * (b + c) + d) * 0.125f; };
  parallel_rows(fh, [&](int y) {
    const float* f = fine.row(y);
    float* s = scratch.row(y);
    for (int x = 0; x < w; ++x) {
      const int x0 = std::max(2 * x - 1, 0), x3 = std::min(2 * x + 2, fw - 1);
      s[x] = tap(f[x0], f[2 * x], f[2 * x + 1], f[x3]);
    }
  });
  parallel_rows(h, [&](int y) {
    const float* a = scratch.row(std::max(2 * y - 1, 0));
    const float* b = scratch.row(2 * y);
    const float* c = scratch.row(2 * y + 1);
    const float* d = scratch.row(std::min(2 * y + 2, fh - 1));
    float* o = out.row(y);
    for (int x = 0; x < w; ++x) o[x] = tap(a[x], b[x], c[x], d[x]);
  });
}

void make_texels(const ImageF& intensity, const ImageF& depth, Image<IntensityTexel>& out) {
  const int w = intensity.width(), h = intensity.height();
  out.resize(w, h);
  parallel_rows(h, [&](int y) {
    const float* i0 = intensity.row(y);
    const float* iu = intensity.row(std::max(y - 1, 0));
    const float* id = intensity.row(std::min(y + 1, h - 1));
    const float sv = (y == 0 || y == h - 1) ? 1.0f : 0.5f;
    const float* dr = depth.row(y);
    IntensityTexel* o = out.row(y);
    for (int x = 0; x < w; ++x) {
      const int xl = std::max(x - 1, 0), xr = std::min(x + 1, w - 1);
      const float su = (xr - xl) == 2 ? 0.5f : 1.0f;
      o[x] = {i0[x], (i0[xr] - i0[xl]) * su, (id[x] - iu[x]) * sv, dr[x]};
    }
  });
}

int make_vertex_map(const ImageF& depth, const PinholeCamera& camera, Image<Eigen::Vector3f>& vertex) {
  const int w = depth.width(), h = depth.height();
  vertex.resize(w, h);
  const float fx = float(camera.fx), fy = float(camera.fy), cx = float(camera.cx), cy = float(camera.cy);
  parallel_rows(h, [&](int y) {
    const float* d = depth.row(y);
    Eigen::Vector3f* v = vertex.row(y);
    const float yn = (float(y) - cy) / fy;
    for (int x = 0; x < w; ++x)
      v[x] = d[x] > 0.0f ? Eigen::Vector3f((float(x) - cx) / fx * d[x], yn * d[x], d[x])
                         : Eigen::Vector3f::Zero();
  });
  int valid = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) valid += depth(x, y) > 0.0f;
  return valid;
}

void make_normal_map(const ImageF& depth, const Image<Eigen::Vector3f>& vertex,
                     double discontinuity_ratio, Image<Eigen::Vector3f>& normal) {
  const int w = depth.width(), h = depth.height();
  normal.resize(w, h);
  const float ratio = 2.0f * static_cast<float>(discontinuity_ratio);
  parallel_rows(h, [&](int y) {
    Eigen::Vector3f* n = normal.row(y);
    n[0].setZero();
    n[w - 1].setZero();
    if (y == 0 || y == h - 1) {
      for (int x = 0; x < w; ++x) n[x].setZero();
      return;
    }
    const float* d0 = depth.row(y);
    const float* du = depth.row(y - 1);
    const float* dd = depth.row(y + 1);
    const Eigen::Vector3f* v0 = vertex.row(y);
    const Eigen::Vector3f* vu = vertex.row(y - 1);
    const Eigen::Vector3f* vd = vertex.row(y + 1);
    for (int x = 1; x < w - 1; ++x) {
      n[x].setZero();
      const float z = d0[x], lim = ratio * z;
      // Invalid neighbours (0) fail the test too, as z > 0 and lim < z.
      if (!(z > 0.0f) || std::abs(d0[x - 1] - z) > lim || std::abs(d0[x + 1] - z) > lim ||
          std::abs(du[x] - z) > lim || std::abs(dd[x] - z) > lim)
        continue;
      const Eigen::Vector3f c = (v0[x + 1] - v0[x - 1]).cross(vd[x] - vu[x]);
      const float len2 = c.squaredNorm();
      if (!(len2 > 0.0f)) continue;
      // Facing the camera: n . p < 0.
      const float s = (c.dot(v0[x]) > 0.0f ? -1.0f : 1.0f) / std::sqrt(len2);
      n[x] = c * s;
    }
  });
}

}  // namespace objscan::odometry
