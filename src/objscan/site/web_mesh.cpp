#include "objscan/site/web_mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "objscan/core/atomic_file.h"
#include "objscan/core/error.h"
#include "objscan/io/ply.h"

namespace objscan::site {

void WebMeshOptions::check() const {
  require(max_triangles >= 100, "web mesh max_triangles must be >= 100, got {}", max_triangles);
}

namespace {

// One clustering pass at cell size h.
TriangleMesh cluster(const TriangleMesh& m, double h) {
  std::unordered_map<std::uint64_t, int> cell_of;
  cell_of.reserve(m.vertices.size() / 2);
  std::vector<int> new_index(m.vertices.size());
  std::vector<Eigen::Vector3d> sum;
  std::vector<Eigen::Vector3d> colour;
  std::vector<int> count;
  const bool colors = m.has_colors();
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    const Eigen::Vector3f& p = m.vertices[i];
    const auto q = [&](float x) {
      return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(x / h)) + (1 << 20)) & 0x1fffff;
    };
    const std::uint64_t key = q(p.x()) | q(p.y()) << 21 | q(p.z()) << 42;
    auto [it, fresh] = cell_of.try_emplace(key, static_cast<int>(sum.size()));
    if (fresh) {
      sum.emplace_back(Eigen::Vector3d::Zero());
      colour.emplace_back(Eigen::Vector3d::Zero());
      count.push_back(0);
    }
    const int c = it->second;
    new_index[i] = c;
    sum[static_cast<std::size_t>(c)] += p.cast<double>();
    if (colors) colour[static_cast<std::size_t>(c)] += Eigen::Vector3d(m.colors[i].r, m.colors[i].g, m.colors[i].b);
    ++count[static_cast<std::size_t>(c)];
  }
  TriangleMesh out;
  for (std::size_t c = 0; c < sum.size(); ++c) {
    out.vertices.push_back((sum[c] / count[c]).cast<float>());
    if (colors) {
      const Eigen::Vector3d k = colour[c] / count[c];
      out.colors.push_back({static_cast<std::uint8_t>(std::lround(k.x())),
                            static_cast<std::uint8_t>(std::lround(k.y())),
                            static_cast<std::uint8_t>(std::lround(k.z()))});
    }
  }
  std::vector<std::array<int, 3>> tris;
  for (const Eigen::Vector3i& t : m.triangles) {
    const int a = new_index[static_cast<std::size_t>(t[0])], b = new_index[static_cast<std::size_t>(t[1])],
              d = new_index[static_cast<std::size_t>(t[2])];
    if (a == b || b == d || a == d) continue;
    // Rotated so the smallest index leads (keeps the winding), for duplicates to meet.
    std::array<int, 3> k{a, b, d};
    std::rotate(k.begin(), std::min_element(k.begin(), k.end()), k.end());
    tris.push_back(k);
  }
  std::sort(tris.begin(), tris.end());
  tris.erase(std::unique(tris.begin(), tris.end()), tris.end());
  for (const auto& k : tris) out.triangles.emplace_back(k[0], k[1], k[2]);
  return out;
}

double mean_edge(const TriangleMesh& m) {
  double s = 0.0;
  const std::size_t step = std::max<std::size_t>(1, m.triangles.size() / 10000);
  std::size_t n = 0;
  for (std::size_t i = 0; i < m.triangles.size(); i += step, ++n) {
    const Eigen::Vector3i& t = m.triangles[i];
    s += (m.vertices[static_cast<std::size_t>(t[1])] - m.vertices[static_cast<std::size_t>(t[0])]).norm();
  }
  return n ? s / double(n) : 0.0;
}

}  // namespace

TriangleMesh simplify_for_web(const TriangleMesh& m, const WebMeshOptions& o, double* cell_m) {
  o.check();
  if (cell_m) *cell_m = 0.0;
  if (m.triangles.size() <= o.max_triangles) {
    TriangleMesh out = m;
    out.normals.clear();
    return out;
  }
  // Triangles fall as the square of the cell: start there, grow until few enough.
  double h = std::max(1e-4, mean_edge(m) * std::sqrt(double(m.triangles.size()) / double(o.max_triangles)));
  for (;;) {
    TriangleMesh out = cluster(m, h);
    if (out.triangles.size() <= o.max_triangles) {
      if (cell_m) *cell_m = h;
      return out;
    }
    h *= 1.2;
  }
}

std::string base64(const std::string& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const std::uint32_t v = std::uint32_t(std::uint8_t(in[i])) << 16 | std::uint32_t(std::uint8_t(in[i + 1])) << 8 |
                            std::uint8_t(in[i + 2]);
    out += {k[v >> 18], k[(v >> 12) & 63], k[(v >> 6) & 63], k[v & 63]};
  }
  if (i + 1 == in.size()) {
    const std::uint32_t v = std::uint32_t(std::uint8_t(in[i])) << 16;
    out += {k[v >> 18], k[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == in.size()) {
    const std::uint32_t v = std::uint32_t(std::uint8_t(in[i])) << 16 | std::uint32_t(std::uint8_t(in[i + 1])) << 8;
    out += {k[v >> 18], k[(v >> 12) & 63], k[(v >> 6) & 63], '='};
  }
  return out;
}

WebMesh write_web_mesh(const std::filesystem::path& mesh_path, const inspect::Region& region, const std::string& id,
                       const std::filesystem::path& ply, const std::filesystem::path& script, const WebMeshOptions& o) {
  const TriangleMesh source = io::read_ply_mesh(mesh_path);
  WebMesh w;
  w.source_triangles = source.triangles.size();
  const TriangleMesh web = simplify_for_web(inspect::crop(source, region), o);
  w.triangles = web.triangles.size();
  io::write_ply(ply, web);
  const std::string bytes = read_file(ply);
  w.ply_bytes = bytes.size();
  const std::string js = "objscanMesh(" + nlohmann::json(id).dump() + ", \"" + base64(bytes) + "\");\n";
  w.script_bytes = js.size();
  write_file_atomic(script, js);
  return w;
}

}  // namespace objscan::site
