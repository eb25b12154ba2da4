// PLY reading (see ply.h). The body is read by one template over the two
// value sources of ply_body.h.
#include "objscan/io/ply.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>

#include "objscan/core/atomic_file.h"
#include "objscan/core/error.h"
#include "objscan/io/ply_body.h"
#include "objscan/io/ply_header.h"

namespace objscan::io {

namespace fs = std::filesystem;
using detail::PlyElement;
using detail::PlyHeader;
using detail::PlyProperty;
using detail::PlyType;

namespace {

// What a vertex property feeds.
enum class Slot : std::uint8_t { kX, kY, kZ, kNx, kNy, kNz, kRed, kGreen, kBlue, kNone };

Slot slot_of(std::string_view name) {
  static constexpr std::array<std::pair<std::string_view, Slot>, 15> kNames{{
      {"x", Slot::kX}, {"y", Slot::kY}, {"z", Slot::kZ},
      {"nx", Slot::kNx}, {"ny", Slot::kNy}, {"nz", Slot::kNz},
      {"normal_x", Slot::kNx}, {"normal_y", Slot::kNy}, {"normal_z", Slot::kNz},
      {"red", Slot::kRed}, {"green", Slot::kGreen}, {"blue", Slot::kBlue},
      {"diffuse_red", Slot::kRed}, {"diffuse_green", Slot::kGreen}, {"diffuse_blue", Slot::kBlue},
  }};
  for (const auto& [n, s] : kNames)
    if (n == name) return s;
  return Slot::kNone;
}

// A colour channel value of the given type as 8 bits: uchar as is, float in
// [0, 1] scaled by 255, ushort scaled down by 257; clamped.
std::uint8_t to_channel(double v, PlyType t) {
  if (detail::ply_type_is_float(t)) v *= 255.0;
  else if (t == PlyType::kUint16) v /= 257.0;
  return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
}

struct VertexLayout {
  std::vector<Slot> slots;  // per property
  bool has_normals = false, has_colors = false;
};

VertexLayout vertex_layout(const PlyElement& e, const std::string& file) {
  VertexLayout l;
  std::array<bool, 9> seen{};
  for (const PlyProperty& p : e.properties) {
    Slot s = p.is_list ? Slot::kNone : slot_of(p.name);
    l.slots.push_back(s);
    if (s != Slot::kNone) seen[static_cast<int>(s)] = true;
  }
  if (!(seen[0] && seen[1] && seen[2])) throw_for_file(file, "PLY vertex element has no x, y and z");
  l.has_normals = seen[3] && seen[4] && seen[5];
  l.has_colors = seen[6] && seen[7] && seen[8];
  return l;
}

// Index of the face element's vertex list ("vertex_indices" or "vertex_index").
int face_list_property(const PlyElement& e, const std::string& file) {
  for (std::size_t i = 0; i < e.properties.size(); ++i) {
    const PlyProperty& p = e.properties[i];
    if (p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index")) return static_cast<int>(i);
  }
  throw_for_file(file, "PLY face element has no list property vertex_indices");
}

template <typename Source>
class BodyReader {
 public:
  BodyReader(const PlyHeader& h, Source& src, detail::PlyWhere& where)
      : header_(h), src_(src), where_(where), file_(*where.file) {}

  TriangleMesh read(bool with_faces) {
    const PlyElement* vertex = header_.find("vertex");
    if (!vertex) throw_for_file(file_, "PLY has no vertex element");
    vertex_count_ = vertex->count;
    bool vertices_done = false;
    for (const PlyElement& e : header_.elements) {
      if (vertices_done && !with_faces) break;
      if (&e == vertex) {
        read_vertices(e);
        vertices_done = true;
      } else if (e.name == "face" && with_faces) {
        read_faces(e);
      } else {
        skip_element(e);
      }
    }
    return std::move(mesh_);
  }

 private:
  // The fewest body bytes one item of e can take: its binary size (a list
  // at least its count), or in ascii one character per value.
  static std::size_t min_item_bytes(const PlyElement& e) {
    if constexpr (Source::kAscii) return e.properties.size();
    std::size_t n = 0;
    for (const PlyProperty& p : e.properties)
      n += detail::ply_type_size(p.is_list ? p.count_type : p.type);
    return n;
  }

  void enter(const PlyElement& e) {
    const std::size_t min_item_bytes = BodyReader::min_item_bytes(e);
    where_.element = e.name;
    where_.count = e.count;
    where_.item = 0;
    // A count the remaining bytes cannot hold: fail before allocating.
    if (min_item_bytes > 0 && e.count > src_.remaining() / min_item_bytes) {
      where_.item = src_.remaining() / min_item_bytes;
      throw FormatError(fmt::format("{}: truncated PLY: the body ends in {}", file_, where_.describe()));
    }
  }

  double read_value(const PlyProperty& p) { return src_.read(p.type); }

  void skip_property(const PlyProperty& p) {
    if (!p.is_list) {
      src_.read(p.type);
      return;
    }
    const std::size_t n = list_length(p);
    for (std::size_t k = 0; k < n; ++k) src_.read(p.type);
  }

  std::size_t list_length(const PlyProperty& p) {
    const double n = src_.read(p.count_type);
    if (n < 0 || n != std::floor(n))
      throw FormatError(fmt::format("{}: PLY: bad list length {} in {}", file_, n, where_.describe()));
    return static_cast<std::size_t>(n);
  }

  void read_vertices(const PlyElement& e) {
    const VertexLayout l = vertex_layout(e, file_);
    enter(e);
    mesh_.vertices.resize(e.count);
    if (l.has_normals) mesh_.normals.resize(e.count);
    if (l.has_colors) mesh_.colors.resize(e.count);
    if constexpr (!Source::kAscii) {
      if (read_packed_vertices(e, l)) return;
    }
    for (std::size_t i = 0; i < e.count; ++i) {
      where_.item = i;
      for (std::size_t k = 0; k < e.properties.size(); ++k) store(e.properties[k], l, l.slots[k], i);
    }
  }

  // The layout of objscan's, Open3D's and most writers' binary meshes, in
  // the machine's byte order: float positions and normals, uchar colours,
  // other scalar properties skipped, read by offset without a conversion
  // per value (10x the general path). False for any other layout.
  bool read_packed_vertices(const PlyElement& e, const VertexLayout& l) {
    if (!src_.native()) return false;
    std::array<std::ptrdiff_t, 9> offset;
    offset.fill(-1);
    std::size_t stride = 0;
    for (std::size_t k = 0; k < e.properties.size(); ++k) {
      const PlyProperty& p = e.properties[k];
      if (p.is_list) return false;
      const int si = static_cast<int>(l.slots[k]);
      const PlyType want = si < 6 ? PlyType::kFloat32 : PlyType::kUint8;
      if (l.slots[k] != Slot::kNone && (p.type != want || offset[si] >= 0)) return false;
      if (l.slots[k] != Slot::kNone) offset[si] = static_cast<std::ptrdiff_t>(stride);
      stride += detail::ply_type_size(p.type);
    }
    const char* body = src_.take(stride * e.count);
    for (std::size_t i = 0; i < e.count; ++i) {
      const char* b = body + i * stride;
      for (int a = 0; a < 3; ++a) std::memcpy(&mesh_.vertices[i][a], b + offset[a], sizeof(float));
      if (l.has_normals)
        for (int a = 0; a < 3; ++a) std::memcpy(&mesh_.normals[i][a], b + offset[3 + a], sizeof(float));
      if (l.has_colors) {
        Rgb8& c = mesh_.colors[i];
        c.r = static_cast<std::uint8_t>(b[offset[6]]);
        c.g = static_cast<std::uint8_t>(b[offset[7]]);
        c.b = static_cast<std::uint8_t>(b[offset[8]]);
      }
    }
    return true;
  }

  void store(const PlyProperty& p, const VertexLayout& l, Slot s, std::size_t i) {
    if (s == Slot::kNone) return skip_property(p);
    const double v = read_value(p);
    const int si = static_cast<int>(s);
    if (si < 3) mesh_.vertices[i][si] = static_cast<float>(v);
    else if (si < 6) {
      if (l.has_normals) mesh_.normals[i][si - 3] = static_cast<float>(v);
    } else if (l.has_colors) {
      Rgb8& c = mesh_.colors[i];
      (si == 6 ? c.r : si == 7 ? c.g : c.b) = to_channel(v, p.type);
    }
  }

  void read_faces(const PlyElement& e) {
    const int list = face_list_property(e, file_);
    enter(e);
    mesh_.triangles.reserve(e.count);
    if constexpr (!Source::kAscii) {
      if (read_packed_triangles(e)) return;
    }
    std::vector<int> poly;
    for (std::size_t i = 0; i < e.count; ++i) {
      where_.item = i;
      for (int k = 0; k < static_cast<int>(e.properties.size()); ++k) {
        if (k != list) skip_property(e.properties[k]);
        else read_polygon(e.properties[k], poly);
      }
      // A fan from the first vertex: quads and convex polygons to triangles.
      for (std::size_t j = 2; j < poly.size(); ++j) mesh_.triangles.emplace_back(poly[0], poly[j - 1], poly[j]);
    }
  }

  // Faces of one property, a list of uchar count and int or uint indices, in
  // the machine's byte order, every face a triangle: read by offset. Stops
  // (false) before anything is consumed for any other layout, and hands a
  // face that is not a triangle, with all after it, to the general path.
  bool read_packed_triangles(const PlyElement& e) {
    if (!src_.native() || e.properties.size() != 1) return false;
    const PlyProperty& p = e.properties[0];
    if (p.count_type != PlyType::kUint8 || (p.type != PlyType::kInt32 && p.type != PlyType::kUint32)) return false;
    constexpr std::size_t kFace = 1 + 3 * sizeof(std::uint32_t);
    std::size_t i = 0;
    for (; i < e.count && src_.remaining() >= kFace; ++i) {
      where_.item = i;
      const char* b = src_.take(0);
      if (static_cast<std::uint8_t>(b[0]) != 3) break;
      std::array<std::uint32_t, 3> v;
      std::memcpy(v.data(), b + 1, sizeof(v));
      for (const std::uint32_t k : v)
        if (k >= vertex_count_)  // int -1 reads as 2^32 - 1
          throw FormatError(fmt::format("{}: PLY: {} refers to vertex {} of {}", file_, where_.describe(),
                                        p.type == PlyType::kInt32 ? double(std::int32_t(k)) : double(k),
                                        vertex_count_));
      src_.take(kFace);
      mesh_.triangles.emplace_back(int(v[0]), int(v[1]), int(v[2]));
    }
    std::vector<int> poly;
    for (; i < e.count; ++i) {  // a polygon, or a truncated body: the general path says which
      where_.item = i;
      read_polygon(p, poly);
      for (std::size_t j = 2; j < poly.size(); ++j) mesh_.triangles.emplace_back(poly[0], poly[j - 1], poly[j]);
    }
    return true;
  }

  void read_polygon(const PlyProperty& p, std::vector<int>& poly) {
    const std::size_t n = list_length(p);
    if (n < 3) throw FormatError(fmt::format("{}: PLY: {} has {} vertices", file_, where_.describe(), n));
    poly.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      const double v = src_.read(p.type);
      if (v < 0 || v >= static_cast<double>(vertex_count_) || v != std::floor(v))
        throw FormatError(fmt::format("{}: PLY: {} refers to vertex {} of {}", file_, where_.describe(), v,
                                      vertex_count_));
      poly[k] = static_cast<int>(v);
    }
  }

  void skip_element(const PlyElement& e) {
    const std::size_t fixed = e.fixed_size();
    enter(e);
    if constexpr (requires(Source s) { s.skip(std::size_t{}); }) {
      if (fixed > 0) return src_.skip(fixed * e.count);
    }
    for (std::size_t i = 0; i < e.count; ++i) {
      where_.item = i;
      for (const PlyProperty& p : e.properties) skip_property(p);
    }
  }

  const PlyHeader& header_;
  Source& src_;
  detail::PlyWhere& where_;
  const std::string& file_;
  std::size_t vertex_count_ = 0;
  TriangleMesh mesh_;
};

TriangleMesh read_ply(const fs::path& path, bool with_faces) {
  const std::string file = path.string();
  const std::string text = read_file(path);
  const PlyHeader h = detail::parse_ply_header(text, file);
  const std::string_view body = std::string_view(text).substr(h.body_offset);
  detail::PlyWhere where{&file, {}, 0, 0};
  if (h.encoding == PlyEncoding::kAscii) {
    detail::PlyAsciiSource src(body, h.body_line, where);
    return BodyReader(h, src, where).read(with_faces);
  }
  detail::PlyBinarySource src(body, h.encoding == PlyEncoding::kBinaryBigEndian, where);
  return BodyReader(h, src, where).read(with_faces);
}

// The start of a file, enough to hold any reasonable PLY header.
std::string read_head(const fs::path& path, std::size_t max_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_for_file<IoError>(path.string(), "cannot open for reading");
  std::string s(max_bytes, '\0');
  in.read(s.data(), static_cast<std::streamsize>(max_bytes));
  s.resize(static_cast<std::size_t>(in.gcount()));
  return s;
}

}  // namespace

PlyInfo read_ply_info(const fs::path& path) {
  const PlyHeader h = detail::parse_ply_header(read_head(path, 1 << 20), path.string());
  PlyInfo info;
  info.encoding = h.encoding;
  if (const PlyElement* v = h.find("vertex")) {
    info.vertex_count = v->count;
    const VertexLayout l = vertex_layout(*v, path.string());
    info.has_normals = l.has_normals;
    info.has_colors = l.has_colors;
  }
  if (const PlyElement* f = h.find("face")) info.face_count = f->count;
  return info;
}

TriangleMesh read_ply_mesh(const fs::path& path) { return read_ply(path, true); }

PointCloud read_ply_point_cloud(const fs::path& path) {
  TriangleMesh m = read_ply(path, false);
  PointCloud c;
  c.points = std::move(m.vertices);
  c.normals = std::move(m.normals);
  c.colors = std::move(m.colors);
  return c;
}

}  // namespace objscan::io
