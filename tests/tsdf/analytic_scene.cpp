#include "analytic_scene.h"

#include <cmath>
#include <limits>

namespace objscan::tsdf::testing {

double AnalyticScene::sdf(const Eigen::Vector3d& p) const {
  double d = std::numeric_limits<double>::infinity();
  for (const Sphere& s : spheres) d = std::min(d, (p - s.center).norm() - s.radius_m);
  if (floor_z) d = std::min(d, p.z() - *floor_z);
  return d;
}

Eigen::Vector3d AnalyticScene::normal(const Eigen::Vector3d& p) const {
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  for (const Sphere& s : spheres) {
    const double d = (p - s.center).norm() - s.radius_m;
    if (d < best) {
      best = d;
      n = (p - s.center).normalized();
    }
  }
  if (floor_z && p.z() - *floor_z < best) n = Eigen::Vector3d::UnitZ();
  return n;
}

std::optional<double> AnalyticScene::hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max) const {
  double best = t_max;
  for (const Sphere& s : spheres) {
    const Eigen::Vector3d oc = o - s.center;
    const double b = oc.dot(d), c = oc.squaredNorm() - s.radius_m * s.radius_m;
    const double disc = b * b - c;
    if (disc < 0) continue;
    const double t = -b - std::sqrt(disc);
    if (t > 0 && t < best) best = t;
  }
  if (floor_z && std::abs(d.z()) > 1e-12) {
    const double t = (*floor_z - o.z()) / d.z();
    if (t > 0 && t < best && o.z() > *floor_z) best = t;
  }
  if (best < t_max) return best;
  return std::nullopt;
}

Rgb8 AnalyticScene::color(const Eigen::Vector3d& p) {
  auto ch = [](double v) { return static_cast<std::uint8_t>(std::lround(127.5 + 100.0 * std::sin(v))); };
  return Rgb8{ch(7.0 * p.x()), ch(5.0 * p.y() + 1.0), ch(6.0 * p.z() + 2.0)};
}

RgbdFrame AnalyticScene::render(const PinholeCamera& cam, const Pose& world_from_camera, double depth_max_m) const {
  RgbdFrame f;
  f.depth_m.resize(cam.width, cam.height, 0.0f);
  f.color.resize(cam.width, cam.height, Rgb8{});
  const Eigen::Vector3d o = world_from_camera.translation();
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const Eigen::Vector3d ray_c = cam.unproject<double>(x, y, 1.0);
      const Eigen::Vector3d d = (world_from_camera.linear() * ray_c).normalized();
      const auto t = hit(o, d);
      if (!t) continue;
      const double z = *t / ray_c.norm();
      if (z > depth_max_m) continue;
      f.depth_m(x, y) = static_cast<float>(z);
      f.color(x, y) = color(o + *t * d);
    }
  f.world_from_camera_gt = world_from_camera;
  return f;
}

Pose look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  if (std::abs(z.dot(up)) > 0.99) up = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x = z.cross(up).normalized();  // image x to the right
  const Eigen::Vector3d y = z.cross(x);                 // image y down
  Pose T = Pose::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = eye;
  return T;
}

std::vector<Pose> orbit(const Eigen::Vector3d& target, double radius_m, double height_m, int n) {
  std::vector<Pose> poses;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n;
    poses.push_back(look_at(target + Eigen::Vector3d(radius_m * std::cos(a), radius_m * std::sin(a), height_m), target));
  }
  return poses;
}

std::vector<Pose> all_around(const Eigen::Vector3d& target, double radius_m, int n) {
  std::vector<Pose> poses;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1.0 - z * z);
    const Eigen::Vector3d dir(r * std::cos(golden * i), r * std::sin(golden * i), z);
    poses.push_back(look_at(target + radius_m * dir, target));
  }
  return poses;
}

PinholeCamera test_camera(double scale) { return PinholeCamera::primesense().scaled(scale); }

AnalyticScene ball_on_floor() {
  AnalyticScene s = ball(Eigen::Vector3d(0.0132, -0.0217, 0.25), 0.2);
  s.floor_z = 0.0;
  return s;
}

AnalyticScene ball(const Eigen::Vector3d& center, double radius_m) {
  AnalyticScene s;
  s.spheres.push_back({center, radius_m});
  return s;
}

double best_view_cosine(const AnalyticScene& scene, const PinholeCamera& cam, const std::vector<Pose>& poses,
                        const Eigen::Vector3d& s) {
  const Eigen::Vector3d n = scene.normal(s);
  double best = 0.0;
  for (const Pose& pose : poses) {
    const Eigen::Vector3d p_c = pose.inverse() * s;
    if (p_c.z() <= 0) continue;
    const Eigen::Vector2d uv = cam.project(p_c);
    if (!cam.in_image(uv.x(), uv.y())) continue;
    const Eigen::Vector3d to_s = s - pose.translation();
    const double dist = to_s.norm();
    const auto t = scene.hit(pose.translation(), to_s / dist);
    if (!t || std::abs(*t - dist) > 1e-4) continue;  // occluded
    best = std::max(best, -n.dot(to_s / dist));
  }
  return best;
}

void fuse(TsdfVolume& volume, const AnalyticScene& scene, const PinholeCamera& camera, const std::vector<Pose>& poses) {
  for (const Pose& pose : poses) volume.integrate(scene.render(camera, pose), camera, pose);
}

const FusedBall& fused_ball() {
  static const FusedBall ball = [] {
    FusedBall b{ball_on_floor(), orbit(Eigen::Vector3d(0, 0, 0.2), 0.8, 0.5, 24), TsdfVolume()};
    fuse(b.volume, b.scene, test_camera(), b.poses);
    return b;
  }();
  return ball;
}

}  // namespace objscan::tsdf::testing
