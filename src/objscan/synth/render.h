// Exact rendering of a scene by ray casting (one ray through each pixel
// centre, analytic intersections), parallel over rows with TBB. The output
// does not depend on the thread count.
#pragma once

#include <cstdint>
#include <optional>

#include <Eigen/Core>

#include "objscan/core/camera.h"
#include "objscan/core/image.h"
#include "objscan/core/se3.h"
#include "objscan/synth/scene.h"

namespace objscan::synth {

struct RenderOptions {
  bool shading = true;             // Lambert shading by the scene's light; false: albedo only
  Rgb8 background{0, 0, 0};        // colour where a ray meets nothing
  double max_distance_m = 50.0;    // rays end here: farther surfaces are not hit (depth 0)

  void check() const;
};

// The exact view of one pose: what the sensor model (noise.h) starts from.
struct RenderBuffers {
  ImageF depth_m;            // z along the optical axis (not the ray length); 0 = no hit
  ImageRgb8 color;           // shaded albedo filtered to the pixel footprint, rounded to 8 bits
  ImageF cos_incidence;      // |n . ray| at the hit in [0, 1]; 0 where no hit
  ImageU8 projector_lit;     // 1 where the projector sees the point (empty unless requested)
  Image<std::int32_t> primitive;  // index of the primitive hit (Scene::primitives()); -1 where no hit
};

// Renders the view from world_from_camera into out (buffers are reused).
// If projector_in_camera is given, also tests for each hit whether the
// segment to the projector is free (structured-light shadows).
void render_exact(const Scene& scene, const PinholeCamera& camera, const Pose& world_from_camera,
                  const RenderOptions& options, RenderBuffers& out,
                  const std::optional<Eigen::Vector3d>& projector_in_camera = std::nullopt);

// The unit ray direction through pixel (u, v), in the camera frame, and its
// z component (depth = t * z).
Eigen::Vector3d pixel_ray(const PinholeCamera& camera, double u, double v);

// The size of the surface patch one pixel sees, along its longest side, at
// ray distance t with incidence cosine cos_incidence (capped at 0.1): the
// texture is filtered to it (texture.h), so far and grazing surfaces show
// their mean colour instead of aliasing.
double pixel_footprint_m(const PinholeCamera& camera, double t_m, double cos_incidence);

}  // namespace objscan::synth
