#include "objscan/synth/render.h"

#include <algorithm>
#include <cmath>

#include "objscan/core/error.h"
#include "objscan/core/parallel.h"

namespace objscan::synth {

namespace {

// Shadow rays start this far from the surface (metres), above double rounding.
constexpr double kShadowEpsilonM = 1e-7;

std::uint8_t to_byte(float v) {  // rounds to nearest (the value is >= 0 after clamping)
  return static_cast<std::uint8_t>(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f);
}

struct RowContext {
  const Scene& scene;
  const PinholeCamera& camera;
  const Pose& world_from_camera;
  const RenderOptions& options;
  const std::optional<Eigen::Vector3d> projector_in_world;
  RenderBuffers& out;
};

void render_pixel(const RowContext& c, int x, int y) {
  const Eigen::Vector3d ray_in_camera = pixel_ray(c.camera, x, y);
  const Eigen::Vector3d dir = c.world_from_camera.linear() * ray_in_camera;
  const Eigen::Vector3d origin = c.world_from_camera.translation();
  const auto hit = c.scene.first_hit(origin, dir, 0.0, c.options.max_distance_m);
  if (!hit) {
    c.out.depth_m(x, y) = 0.0f;
    c.out.color(x, y) = c.options.background;
    c.out.cos_incidence(x, y) = 0.0f;
    c.out.primitive(x, y) = -1;
    if (c.projector_in_world) c.out.projector_lit(x, y) = 0;
    return;
  }
  const Eigen::Vector3d p = origin + hit->t * dir;
  const double depth = hit->t * ray_in_camera.z();
  const double cos_incidence = std::abs(hit->normal_in_world.dot(dir));
  c.out.depth_m(x, y) = static_cast<float>(depth);
  c.out.cos_incidence(x, y) = static_cast<float>(cos_incidence);
  c.out.primitive(x, y) = hit->primitive;
  Eigen::Vector3f rgb =
      c.scene.albedo_of(hit->primitive, p, pixel_footprint_m(c.camera, hit->t, cos_incidence));
  if (c.options.shading) rgb = c.scene.shade(rgb, hit->normal_in_world);
  c.out.color(x, y) = {to_byte(rgb.x()), to_byte(rgb.y()), to_byte(rgb.z())};
  if (c.projector_in_world) {
    const Eigen::Vector3d to_projector = *c.projector_in_world - p;
    const double dist = to_projector.norm();
    const bool lit = !c.scene.occluded(p, to_projector / dist, kShadowEpsilonM, dist);
    c.out.projector_lit(x, y) = lit ? 1 : 0;
  }
}

}  // namespace

void RenderOptions::check() const {
  require(std::isfinite(max_distance_m) && max_distance_m > 0.0,
          "render options: max_distance_m must be > 0 (got {})", max_distance_m);
}

Eigen::Vector3d pixel_ray(const PinholeCamera& camera, double u, double v) {
  return Eigen::Vector3d((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, 1.0).normalized();
}

double pixel_footprint_m(const PinholeCamera& camera, double t_m, double cos_incidence) {
  return t_m / std::min(camera.fx, camera.fy) / std::max(cos_incidence, 0.1);
}

void render_exact(const Scene& scene, const PinholeCamera& camera, const Pose& world_from_camera,
                  const RenderOptions& options, RenderBuffers& out,
                  const std::optional<Eigen::Vector3d>& projector_in_camera) {
  camera.check();
  options.check();
  out.depth_m.resize(camera.width, camera.height);
  out.color.resize(camera.width, camera.height);
  out.cos_incidence.resize(camera.width, camera.height);
  out.primitive.resize(camera.width, camera.height);
  std::optional<Eigen::Vector3d> projector_in_world;
  if (projector_in_camera) {
    out.projector_lit.resize(camera.width, camera.height);
    projector_in_world = world_from_camera * *projector_in_camera;
  } else {
    out.projector_lit.resize(0, 0);
  }
  const RowContext context{scene, camera, world_from_camera, options, projector_in_world, out};
  parallel_rows(camera.height, [&](int y) {
    for (int x = 0; x < camera.width; ++x) render_pixel(context, x, y);
  });
}

}  // namespace objscan::synth
