// Ghosting: the same surface fused twice, side by side. When part of a scan
// is fused at poses that are off (a jump, drift, a segment of frames in the
// wrong place), its surface lands beside the surface the other frames built:
// two parallel sheets a few voxels to centimetres apart, facing the same way.
// A thin part (a board, a chair back) also has two parallel sheets, but they
// face opposite ways, and the TSDF blurs copies closer than about two voxels
// into one (thicker) sheet, which consistency measures instead.
//
// For each sampled vertex, probe points along its normal line (both sides,
// offsets in [min_offset_m, max_offset_m]); the vertex is doubled if a mesh
// vertex lies within max_lateral_m of a probe and its normal agrees.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "objscan/core/geometry.h"

namespace objscan::inspect {

struct GhostingOptions {
  double min_offset_m = 0.015;   // the nearest second sheet that counts (below: one blurred sheet)
  double max_offset_m = 0.06;    // the farthest
  double probe_step_m = 0.005;   // spacing of the probes along the normal
  double max_lateral_m = 0.006;  // a vertex this near a probe is on the second sheet
  double min_normal_cos = 0.8;   // and faces the same way: cosine of the angle between the normals

  // Throws InvalidArgument naming the field.
  void check() const;
};

struct Ghosting {
  std::size_t samples = 0;                      // vertices probed
  std::size_t doubled = 0;                      // of those, with a second sheet
  std::vector<std::uint32_t> doubled_vertices;  // which (mesh vertex indices, in sample order)
  double share() const { return samples ? double(doubled) / double(samples) : 0.0; }
};

// Needs normals (TSDF meshes have them); a mesh without any gives samples = 0.
Ghosting measure_ghosting(const TriangleMesh& mesh, std::span<const std::uint32_t> samples,
                          const GhostingOptions& options = {});

}  // namespace objscan::inspect
