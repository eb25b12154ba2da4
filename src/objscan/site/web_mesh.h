// Meshes for the browser: a reconstruction can hold millions of triangles,
// more than a page should download. Vertex clustering (Rossignac & Borrel
// 1993): vertices merged per cell of a grid (their mean position and
// colour), triangles whose corners share a cell dropped, the cell grown
// until at most max_triangles remain. The viewer loads the result as a
// binary PLY wrapped in a script (base64), so that pages work from a file://
// URL too, where browsers refuse to fetch files.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

#include "objscan/core/geometry.h"
#include "objscan/inspect/region.h"

namespace objscan::site {

struct WebMeshOptions {
  std::size_t max_triangles = 100000;  // at most this many in the browser
  // Throws InvalidArgument naming the field.
  void check() const;
};

// The mesh with at most max_triangles triangles (itself if it has no more),
// without normals (the viewer computes them). cell_m: the grid cell used (0 if none).
TriangleMesh simplify_for_web(const TriangleMesh& mesh, const WebMeshOptions& options, double* cell_m = nullptr);

// RFC 4648 base64 of bytes.
std::string base64(const std::string& bytes);

// What a scan's web mesh became.
struct WebMesh {
  std::size_t source_triangles = 0, triangles = 0;
  std::uintmax_t ply_bytes = 0, script_bytes = 0;  // models/<id>.ply and models/<id>.js
};

// Reads `mesh_path`, keeps what lies in `region` (the inspection's object
// region, as the thumbnail shows; inspect/region.h), simplifies it, writes
// `ply` (binary) and `script`: objscanMesh("<id>", "<base64 of the PLY>").
WebMesh write_web_mesh(const std::filesystem::path& mesh_path, const inspect::Region& region, const std::string& id,
                       const std::filesystem::path& ply, const std::filesystem::path& script,
                       const WebMeshOptions& options);

}  // namespace objscan::site
