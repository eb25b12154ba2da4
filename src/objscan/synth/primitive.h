// Solid primitives with exact signed distances and analytic ray spans (no
// sphere tracing), each defined in its local frame and placed rigidly:
//   plane:    the half-space z <= 0 (surface z = 0, outward normal +z);
//   box:      |x| <= hx, |y| <= hy, |z| <= hz;
//   sphere:   |p| <= r;
//   cylinder: x^2 + y^2 <= r^2 and |z| <= h (capped, axis z).
// The signed distances are the exact ones (Quilez, "distance functions",
// https://iquilezles.org/articles/distfunctions/): negative inside.
#pragma once

#include <optional>

#include <Eigen/Core>

#include "objscan/core/se3.h"
#include "objscan/synth/texture.h"

namespace objscan::synth {

enum class Shape { kPlane, kBox, kSphere, kCylinder };

// The part of the line o + t d (d a unit vector) inside a solid:
// t in [t_enter, t_exit]; either end may be infinite for the plane.
struct RaySpan {
  double t_enter = 0.0;
  double t_exit = 0.0;
  Eigen::Vector3d normal_enter_in_local = Eigen::Vector3d::UnitZ();  // outward, where it enters
};

class Primitive {
 public:
  static Primitive plane(const Pose& world_from_local, const Texture& texture);
  static Primitive box(const Pose& world_from_local, const Eigen::Vector3d& half_extents_m,
                       const Texture& texture);
  static Primitive sphere(const Eigen::Vector3d& center_in_world, double radius_m,
                          const Texture& texture);
  static Primitive cylinder(const Pose& world_from_local, double radius_m, double half_height_m,
                            const Texture& texture);

  // The same solid moved rigidly: world_from_local becomes T * world_from_local
  // (its texture moves with it).
  Primitive moved(const Pose& T) const;

  Shape shape() const { return shape_; }
  const Pose& world_from_local() const { return world_from_local_; }
  const Pose& local_from_world() const { return local_from_world_; }
  // box: half extents; sphere: (r, r, r); cylinder: (r, r, half height); plane: unused.
  const Eigen::Vector3d& size() const { return size_; }
  const Texture& texture() const { return texture_; }

  // Exact signed distance (metres; rigid placement keeps distances).
  double sdf_local(const Eigen::Vector3d& p) const;
  double sdf(const Eigen::Vector3d& p_in_world) const { return sdf_local(local_from_world_ * p_in_world); }
  // Outward unit normal of the face nearest to p: the sdf gradient, except on
  // edges where it is not defined (there: one of the adjacent faces).
  Eigen::Vector3d normal_local(const Eigen::Vector3d& p) const;
  // The span of the line o + t d inside the solid, in the local frame
  // (d unit); nullopt when the line misses it.
  std::optional<RaySpan> span_local(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const;

  // Surface area in m^2 (infinite for the plane).
  double area() const;
  // A point of the surface, uniform by area, from three uniforms in [0, 1).
  // Not for the plane (infinite): see sample.h.
  Eigen::Vector3d sample_local(const Eigen::Vector3d& u) const;
  // The radius about the local origin of a ball containing the solid
  // (infinite for the plane).
  double bounding_radius() const;

 private:
  Primitive(Shape shape, const Pose& world_from_local, const Eigen::Vector3d& size,
            const Texture& texture);

  Shape shape_;
  Pose world_from_local_, local_from_world_;
  Eigen::Vector3d size_;
  Texture texture_;
};

}  // namespace objscan::synth
