// The mesh vertices the surface measures look at (ghosting, coverage, the
// thumbnail's view): every k-th vertex, so that at most `max_samples` are
// taken. A TSDF mesh has about one vertex per voxel edge crossing, so a
// stride over its vertices samples the surface about evenly by area.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "objscan/core/geometry.h"

namespace objscan::inspect {

// Indices of the sampled vertices, in order (deterministic); empty for an
// empty mesh. Vertices without a unit normal are skipped when the mesh has normals.
std::vector<std::uint32_t> sample_vertices(const TriangleMesh& mesh, std::size_t max_samples);

}  // namespace objscan::inspect
