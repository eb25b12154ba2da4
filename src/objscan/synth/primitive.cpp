#include "objscan/synth/primitive.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "objscan/core/error.h"

namespace objscan::synth {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTiny = 1e-300;  // a direction component below this is parallel
constexpr double kPi = std::numbers::pi;

double sign(double v) { return v < 0.0 ? -1.0 : 1.0; }

// --- signed distances -------------------------------------------------------

double sdf_box(const Eigen::Vector3d& p, const Eigen::Vector3d& h) {
  const Eigen::Vector3d q = p.cwiseAbs() - h;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

double sdf_cylinder(const Eigen::Vector3d& p, double r, double h) {
  const Eigen::Vector2d d(p.head<2>().norm() - r, std::abs(p.z()) - h);
  return std::min(d.maxCoeff(), 0.0) + d.cwiseMax(0.0).norm();
}

// --- normals ------------------------------------------------------------------

Eigen::Vector3d normal_box(const Eigen::Vector3d& p, const Eigen::Vector3d& h) {
  const Eigen::Vector3d q = p.cwiseAbs() - h;
  if (q.maxCoeff() > 0.0) {  // outside: towards the nearest point of the box
    const Eigen::Vector3d g = q.cwiseMax(0.0).cwiseProduct(p.unaryExpr(&sign));
    return g.normalized();
  }
  Eigen::Index axis = 0;
  q.maxCoeff(&axis);
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  n[axis] = sign(p[axis]);
  return n;
}

Eigen::Vector3d radial(const Eigen::Vector3d& p) {
  const double rho = p.head<2>().norm();
  if (rho == 0.0) return Eigen::Vector3d::UnitX();
  return {p.x() / rho, p.y() / rho, 0.0};
}

Eigen::Vector3d normal_cylinder(const Eigen::Vector3d& p, double r, double h) {
  const double d_side = p.head<2>().norm() - r, d_cap = std::abs(p.z()) - h;
  const Eigen::Vector3d cap(0.0, 0.0, sign(p.z()));
  if (d_side > 0.0 || d_cap > 0.0)  // outside
    return (std::max(d_side, 0.0) * radial(p) + std::max(d_cap, 0.0) * cap).normalized();
  return d_side > d_cap ? radial(p) : cap;
}

// --- ray spans ----------------------------------------------------------------

// The interval of t where |o + t d| <= h along one axis; false when empty.
bool slab(double o, double d, double h, double& t0, double& t1) {
  if (std::abs(d) < kTiny) {
    t0 = -kInf;
    t1 = kInf;
    return std::abs(o) <= h;
  }
  t0 = (-h - o) / d;
  t1 = (h - o) / d;
  if (t0 > t1) std::swap(t0, t1);
  return true;
}

std::optional<RaySpan> span_plane(const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  RaySpan s;  // the normal is +z wherever the line enters
  if (std::abs(d.z()) < kTiny) {
    if (o.z() > 0.0) return std::nullopt;
    s.t_enter = -kInf;
    s.t_exit = kInf;
    return s;
  }
  const double t0 = -o.z() / d.z();
  s.t_enter = d.z() < 0.0 ? t0 : -kInf;
  s.t_exit = d.z() < 0.0 ? kInf : t0;
  return s;
}

std::optional<RaySpan> span_box(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                const Eigen::Vector3d& h) {
  RaySpan s;
  s.t_enter = -kInf;
  s.t_exit = kInf;
  int enter_axis = 0;
  for (int a = 0; a < 3; ++a) {
    double t0 = 0.0, t1 = 0.0;
    if (!slab(o[a], d[a], h[a], t0, t1)) return std::nullopt;
    if (t0 > s.t_enter) {
      s.t_enter = t0;
      enter_axis = a;
    }
    s.t_exit = std::min(s.t_exit, t1);
  }
  if (s.t_enter > s.t_exit) return std::nullopt;
  s.normal_enter_in_local = Eigen::Vector3d::Zero();
  s.normal_enter_in_local[enter_axis] = -sign(d[enter_axis]);
  return s;
}

std::optional<RaySpan> span_sphere(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double r) {
  const double b = o.dot(d), c = o.squaredNorm() - r * r;
  const double disc = b * b - c;
  if (disc < 0.0) return std::nullopt;
  const double root = std::sqrt(disc);
  RaySpan s;
  s.t_enter = -b - root;
  s.t_exit = -b + root;
  s.normal_enter_in_local = (o + s.t_enter * d) / r;
  return s;
}

// The span inside the infinite cylinder x^2 + y^2 <= r^2; false when empty.
bool side_span(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double r, double& t0,
               double& t1) {
  const double a = d.head<2>().squaredNorm();
  const double b = o.head<2>().dot(d.head<2>());
  const double c = o.head<2>().squaredNorm() - r * r;
  if (a < kTiny) {
    t0 = -kInf;
    t1 = kInf;
    return c <= 0.0;
  }
  const double disc = b * b - a * c;
  if (disc < 0.0) return false;
  const double root = std::sqrt(disc);
  t0 = (-b - root) / a;
  t1 = (-b + root) / a;
  return true;
}

std::optional<RaySpan> span_cylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double r,
                                     double h) {
  double s0 = 0.0, s1 = 0.0, z0 = 0.0, z1 = 0.0;
  if (!side_span(o, d, r, s0, s1) || !slab(o.z(), d.z(), h, z0, z1)) return std::nullopt;
  RaySpan s;
  s.t_enter = std::max(s0, z0);
  s.t_exit = std::min(s1, z1);
  if (s.t_enter > s.t_exit) return std::nullopt;
  if (s0 > z0)
    s.normal_enter_in_local = radial(o + s.t_enter * d);
  else
    s.normal_enter_in_local = Eigen::Vector3d(0.0, 0.0, -sign(d.z()));
  return s;
}

// --- sampling -----------------------------------------------------------------

Eigen::Vector3d sample_box(const Eigen::Vector3d& u, const Eigen::Vector3d& h) {
  // Face pairs by area: the pair normal to axis a has area 8 h_b h_c.
  const Eigen::Vector3d pair_area(h.y() * h.z(), h.x() * h.z(), h.x() * h.y());
  double pick = u.x() * pair_area.sum();
  int axis = 0;
  while (axis < 2 && pick >= pair_area[axis]) pick -= pair_area[axis++];
  // Reuse the remainder of u.x to choose the side: it is uniform in [0, area).
  const double side = pick < 0.5 * pair_area[axis] ? -1.0 : 1.0;
  const int b = (axis + 1) % 3, c = (axis + 2) % 3;
  Eigen::Vector3d p;
  p[axis] = side * h[axis];
  p[b] = (2.0 * u.y() - 1.0) * h[b];
  p[c] = (2.0 * u.z() - 1.0) * h[c];
  return p;
}

Eigen::Vector3d sample_sphere(const Eigen::Vector3d& u, double r) {
  const double z = 1.0 - 2.0 * u.y(), phi = 2.0 * kPi * u.z();
  const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
  return r * Eigen::Vector3d(rho * std::cos(phi), rho * std::sin(phi), z);
}

Eigen::Vector3d sample_cylinder(const Eigen::Vector3d& u, double r, double h) {
  const double side = 4.0 * kPi * r * h, cap = kPi * r * r;
  const double pick = u.x() * (side + 2.0 * cap);
  const double phi = 2.0 * kPi * u.z();
  if (pick < side)
    return {r * std::cos(phi), r * std::sin(phi), (2.0 * u.y() - 1.0) * h};
  const double rho = r * std::sqrt(u.y());
  return {rho * std::cos(phi), rho * std::sin(phi), pick < side + cap ? -h : h};
}

}  // namespace

Primitive::Primitive(Shape shape, const Pose& world_from_local, const Eigen::Vector3d& size,
                     const Texture& texture)
    : shape_(shape),
      world_from_local_(world_from_local),
      local_from_world_(world_from_local.inverse()),
      size_(size),
      texture_(texture) {
  require((size.array() > 0.0).all() && size.allFinite(),
          "primitive sizes must be finite and > 0 (got {} {} {})", size.x(), size.y(), size.z());
  const Eigen::Matrix3d R = world_from_local.linear();
  require((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-9 &&
              R.determinant() > 0.0,
          "primitive placement must be a rigid motion");
  texture.check();
}

Primitive Primitive::moved(const Pose& T) const { return {shape_, T * world_from_local_, size_, texture_}; }

Primitive Primitive::plane(const Pose& world_from_local, const Texture& texture) {
  return {Shape::kPlane, world_from_local, Eigen::Vector3d::Ones(), texture};
}

Primitive Primitive::box(const Pose& world_from_local, const Eigen::Vector3d& half_extents_m,
                         const Texture& texture) {
  return {Shape::kBox, world_from_local, half_extents_m, texture};
}

Primitive Primitive::sphere(const Eigen::Vector3d& center_in_world, double radius_m,
                            const Texture& texture) {
  Pose world_from_local = Pose::Identity();
  world_from_local.translation() = center_in_world;
  return {Shape::kSphere, world_from_local, Eigen::Vector3d::Constant(radius_m), texture};
}

Primitive Primitive::cylinder(const Pose& world_from_local, double radius_m, double half_height_m,
                              const Texture& texture) {
  return {Shape::kCylinder, world_from_local, Eigen::Vector3d(radius_m, radius_m, half_height_m),
          texture};
}

double Primitive::sdf_local(const Eigen::Vector3d& p) const {
  switch (shape_) {
    case Shape::kPlane: return p.z();
    case Shape::kBox: return sdf_box(p, size_);
    case Shape::kSphere: return p.norm() - size_.x();
    case Shape::kCylinder: return sdf_cylinder(p, size_.x(), size_.z());
  }
  return kInf;
}

Eigen::Vector3d Primitive::normal_local(const Eigen::Vector3d& p) const {
  switch (shape_) {
    case Shape::kPlane: return Eigen::Vector3d::UnitZ();
    case Shape::kBox: return normal_box(p, size_);
    case Shape::kSphere: return p.norm() > 0.0 ? Eigen::Vector3d(p.normalized()) : Eigen::Vector3d::UnitZ();
    case Shape::kCylinder: return normal_cylinder(p, size_.x(), size_.z());
  }
  return Eigen::Vector3d::UnitZ();
}

std::optional<RaySpan> Primitive::span_local(const Eigen::Vector3d& o,
                                             const Eigen::Vector3d& d) const {
  switch (shape_) {
    case Shape::kPlane: return span_plane(o, d);
    case Shape::kBox: return span_box(o, d, size_);
    case Shape::kSphere: return span_sphere(o, d, size_.x());
    case Shape::kCylinder: return span_cylinder(o, d, size_.x(), size_.z());
  }
  return std::nullopt;
}

double Primitive::area() const {
  const Eigen::Vector3d& h = size_;
  switch (shape_) {
    case Shape::kPlane: return kInf;
    case Shape::kBox: return 8.0 * (h.x() * h.y() + h.y() * h.z() + h.x() * h.z());
    case Shape::kSphere: return 4.0 * kPi * h.x() * h.x();
    case Shape::kCylinder: return 4.0 * kPi * h.x() * h.z() + 2.0 * kPi * h.x() * h.x();
  }
  return kInf;
}

Eigen::Vector3d Primitive::sample_local(const Eigen::Vector3d& u) const {
  switch (shape_) {
    case Shape::kPlane: break;
    case Shape::kBox: return sample_box(u, size_);
    case Shape::kSphere: return sample_sphere(u, size_.x());
    case Shape::kCylinder: return sample_cylinder(u, size_.x(), size_.z());
  }
  throw InvalidArgument("sample_local: an infinite plane has no uniform distribution");
}

double Primitive::bounding_radius() const {
  switch (shape_) {
    case Shape::kPlane: return kInf;
    case Shape::kBox: return size_.norm();
    case Shape::kSphere: return size_.x();
    case Shape::kCylinder: return std::hypot(size_.x(), size_.z());
  }
  return kInf;
}

}  // namespace objscan::synth
