// A small software rasteriser for looking at meshes: triangles projected by a
// pinhole camera, a z-buffer, vertex colours and normals interpolated across
// each triangle (barycentric, in screen space), shaded by a light at the
// camera and a key light from the upper left (Lambert). Both sides of a
// triangle are lit alike: TSDF meshes are open surfaces seen from either side.
#pragma once

#include "objscan/core/camera.h"
#include "objscan/core/geometry.h"
#include "objscan/core/image.h"
#include "objscan/core/se3.h"

namespace objscan::inspect {

struct RasterOptions {
  Rgb8 background{238, 240, 244};     // pixels without surface
  Rgb8 default_color{200, 200, 200};  // the surface colour of a mesh without colours
  double near_m = 0.02;               // triangles with a vertex nearer than this are skipped
  double ambient = 0.25;              // light everywhere
  double headlight = 0.5;             // light from the camera
  double key_light = 0.35;            // light from the upper left, behind the camera

  // Throws InvalidArgument naming the field.
  void check() const;
};

// The mesh seen from world_from_camera through `camera` (its width x height).
// Returns how many pixels show surface.
std::size_t rasterize(const TriangleMesh& mesh, const PinholeCamera& camera, const Pose& world_from_camera,
                      ImageRgb8& out, const RasterOptions& options = {});

}  // namespace objscan::inspect
