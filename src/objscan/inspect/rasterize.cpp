#include "objscan/inspect/rasterize.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Geometry>

#include "objscan/core/error.h"
#include "objscan/core/parallel.h"

namespace objscan::inspect {

void RasterOptions::check() const {
  require(std::isfinite(near_m) && near_m > 0, "raster near_m must be > 0, got {}", near_m);
  for (const double w : {ambient, headlight, key_light})
    require(std::isfinite(w) && w >= 0 && w <= 1, "raster light weights must be in [0, 1], got {}", w);
}

namespace {

// A vertex on the screen: pixel position, 1/z, and its camera-frame normal.
struct ScreenVertex {
  float x = 0, y = 0, inv_z = 0;
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();
  bool valid = false;
};

struct Shading {
  Eigen::Vector3f key;  // direction to the key light, camera frame
  float ambient, headlight, key_weight;
};

// Lambert with both sides lit: the light reaching a surface of normal n seen along `ray`.
float light(const Shading& s, const Eigen::Vector3f& n, const Eigen::Vector3f& ray) {
  const float head = std::abs(n.dot(ray));
  const float key = std::abs(n.dot(s.key));
  return std::min(1.0f, s.ambient + s.headlight * head + s.key_weight * key);
}

Rgb8 shade(const Rgb8& c, float l) {
  const auto ch = [&](std::uint8_t v) {
    return static_cast<std::uint8_t>(std::lround(std::min(255.0f, float(v) * l)));
  };
  return {ch(c.r), ch(c.g), ch(c.b)};
}

// Edge function of (a, b) at p (twice the signed area).
float edge(float ax, float ay, float bx, float by, float px, float py) {
  return (bx - ax) * (py - ay) - (by - ay) * (px - ax);
}

struct Band {
  int y0, y1;
};

// Rasterises every triangle overlapping rows [y0, y1) into out and depth.
void draw_band(const TriangleMesh& m, const std::vector<ScreenVertex>& sv, const PinholeCamera& c, const Shading& s,
               const RasterOptions& o, Band band, ImageRgb8& out, std::vector<float>& inv_depth,
               const Eigen::Vector3f* face_normals) {
  const int w = c.width;
  const bool colors = m.has_colors();
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const Eigen::Vector3i& tri = m.triangles[t];
    const ScreenVertex& a = sv[static_cast<std::size_t>(tri[0])];
    const ScreenVertex& b = sv[static_cast<std::size_t>(tri[1])];
    const ScreenVertex& d = sv[static_cast<std::size_t>(tri[2])];
    if (!a.valid || !b.valid || !d.valid) continue;
    const int ymin = std::max(band.y0, static_cast<int>(std::ceil(std::min({a.y, b.y, d.y}) - 0.5f)));
    const int ymax = std::min(band.y1 - 1, static_cast<int>(std::floor(std::max({a.y, b.y, d.y}) - 0.5f)));
    if (ymin > ymax) continue;
    const int xmin = std::max(0, static_cast<int>(std::ceil(std::min({a.x, b.x, d.x}) - 0.5f)));
    const int xmax = std::min(w - 1, static_cast<int>(std::floor(std::max({a.x, b.x, d.x}) - 0.5f)));
    if (xmin > xmax) continue;
    const float area = edge(a.x, a.y, b.x, b.y, d.x, d.y);
    if (std::abs(area) < 1e-12f) continue;
    const float inv_area = 1.0f / area;
    for (int y = ymin; y <= ymax; ++y)
      for (int x = xmin; x <= xmax; ++x) {
        const float px = float(x) + 0.5f, py = float(y) + 0.5f;
        const float wa = edge(b.x, b.y, d.x, d.y, px, py) * inv_area;
        const float wb = edge(d.x, d.y, a.x, a.y, px, py) * inv_area;
        const float wd = 1.0f - wa - wb;
        if (wa < 0 || wb < 0 || wd < 0) continue;
        const float iz = wa * a.inv_z + wb * b.inv_z + wd * d.inv_z;
        float& zb = inv_depth[static_cast<std::size_t>(y * w + x)];
        if (iz <= zb) continue;
        zb = iz;
        Eigen::Vector3f n = face_normals ? face_normals[t] : (wa * a.normal + wb * b.normal + wd * d.normal);
        n.normalize();
        const float z = 1.0f / iz;
        const Eigen::Vector3f ray =
            Eigen::Vector3f(float((px - 0.5 - c.cx) / c.fx) * z, float((py - 0.5 - c.cy) / c.fy) * z, z).normalized();
        Rgb8 base = o.default_color;
        if (colors) {
          const Rgb8 &ca = m.colors[static_cast<std::size_t>(tri[0])], &cb = m.colors[static_cast<std::size_t>(tri[1])],
                     &cd = m.colors[static_cast<std::size_t>(tri[2])];
          const auto mix = [&](std::uint8_t u, std::uint8_t v, std::uint8_t q) {
            return static_cast<std::uint8_t>(std::lround(wa * float(u) + wb * float(v) + wd * float(q)));
          };
          base = {mix(ca.r, cb.r, cd.r), mix(ca.g, cb.g, cd.g), mix(ca.b, cb.b, cd.b)};
        }
        out(x, y) = shade(base, light(s, n, ray));
      }
  }
}

}  // namespace

std::size_t rasterize(const TriangleMesh& m, const PinholeCamera& c, const Pose& world_from_camera, ImageRgb8& out,
                      const RasterOptions& o) {
  o.check();
  c.check();
  out.resize(c.width, c.height, o.background);
  const Eigen::Isometry3f camera_from_world = world_from_camera.inverse().cast<float>();
  const Eigen::Matrix3f rotation = camera_from_world.linear();
  std::vector<ScreenVertex> sv(m.vertices.size());
  const bool normals = m.has_normals();
  parallel_for(
      0, static_cast<std::ptrdiff_t>(m.vertices.size()),
      [&](std::ptrdiff_t i) {
        const auto k = static_cast<std::size_t>(i);
        const Eigen::Vector3f p = camera_from_world * m.vertices[k];
        if (!(p.z() > o.near_m)) return;
        ScreenVertex& v = sv[k];
        v.inv_z = 1.0f / p.z();
        v.x = float(c.fx * p.x() * v.inv_z + c.cx) + 0.5f;  // pixel centres at integers: shift to edges
        v.y = float(c.fy * p.y() * v.inv_z + c.cy) + 0.5f;
        if (normals) v.normal = rotation * m.normals[k];
        v.valid = std::isfinite(v.x) && std::isfinite(v.y);
      },
      4096);
  // Without vertex normals, each triangle's own (camera frame).
  std::vector<Eigen::Vector3f> face;
  if (!normals) {
    face.resize(m.triangles.size());
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
      const Eigen::Vector3i& tri = m.triangles[t];
      const Eigen::Vector3f& a = m.vertices[static_cast<std::size_t>(tri[0])];
      face[t] =
          rotation *
          (m.vertices[static_cast<std::size_t>(tri[1])] - a).cross(m.vertices[static_cast<std::size_t>(tri[2])] - a);
    }
  }
  const Shading s{Eigen::Vector3f(-0.5f, -0.7f, -0.5f).normalized(), float(o.ambient), float(o.headlight),
                  float(o.key_light)};
  std::vector<float> inv_depth(static_cast<std::size_t>(c.width) * static_cast<std::size_t>(c.height), 0.0f);
  constexpr int kBandRows = 32;
  const int bands = (c.height + kBandRows - 1) / kBandRows;
  parallel_for(0, bands, [&](std::ptrdiff_t b) {
    const Band band{static_cast<int>(b) * kBandRows, std::min(c.height, static_cast<int>(b + 1) * kBandRows)};
    draw_band(m, sv, c, s, o, band, out, inv_depth, normals ? nullptr : face.data());
  });
  return static_cast<std::size_t>(std::count_if(inv_depth.begin(), inv_depth.end(), [](float z) { return z > 0; }));
}

}  // namespace objscan::inspect
