#include "objscan/synth/path.h"

#include <array>
#include <cmath>
#include <numbers>
#include <random>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "objscan/core/error.h"
#include "objscan/synth/random.h"
#include "objscan/synth/scenes.h"

namespace objscan::synth {

namespace {

using Eigen::Vector3d;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Random phases of the smooth variations of a path.
struct Phases {
  double distance = 0.0, height = 0.0, sway_a = 0.0, sway_b = 0.0;
};

Phases draw_phases(std::mt19937_64& rng) {
  Phases p;
  p.distance = uniform(rng, 0.0, kTwoPi);
  p.height = uniform(rng, 0.0, kTwoPi);
  p.sway_a = uniform(rng, 0.0, kTwoPi);
  p.sway_b = uniform(rng, 0.0, kTwoPi);
  return p;
}

// Hand jitter: per axis (3 rotation, 3 translation) a sum of sinusoids with
// whole periods over the path's duration.
class Jitter {
 public:
  Jitter(const PathOptions& o, std::mt19937_64& rng) {
    const double duration_s = static_cast<double>(o.frames) / o.fps;
    for (int axis = 0; axis < 6; ++axis) {
      const double sigma = axis < 3 ? o.jitter_rotation_rad : o.jitter_translation_m;
      for (Wave& w : waves_[static_cast<std::size_t>(axis)]) {
        const double hz = uniform(rng, o.jitter_min_hz, o.jitter_max_hz);
        const double periods = std::max(1.0, std::round(hz * duration_s));
        w.omega = kTwoPi * periods / duration_s;
        w.phase = uniform(rng, 0.0, kTwoPi);
        w.amplitude = sigma * std::sqrt(2.0 / kWaves);  // the sum has std sigma
      }
    }
  }
  // [rotation (rad); translation (m)] at time t.
  Vector6d at(double t_s) const {
    Vector6d xi = Vector6d::Zero();
    for (int axis = 0; axis < 6; ++axis)
      for (const Wave& w : waves_[static_cast<std::size_t>(axis)])
        xi[axis] += w.amplitude * std::sin(w.omega * t_s + w.phase);
    return xi;
  }

 private:
  static constexpr int kWaves = 3;
  struct Wave {
    double amplitude = 0.0, omega = 0.0, phase = 0.0;
  };
  std::array<std::array<Wave, kWaves>, 6> waves_;
};

Pose make_pose(const Vector3d& eye, const Eigen::Matrix3d& world_from_camera_rotation) {
  Pose T = Pose::Identity();
  T.linear() = world_from_camera_rotation;
  T.translation() = eye;
  return T;
}

// Orbit at accumulated angle u (radians travelled around the target).
Pose orbit_pose(double u, const PathOptions& o, const Vector3d& target, const Phases& ph) {
  const double start = -std::numbers::pi / 2.0;  // begin on the -y side, looking along +y
  const double r = o.distance_m + o.distance_variation_m * std::sin(3.0 * u + ph.distance);
  const double h = o.height_m + o.height_variation_m * std::sin(2.0 * u + ph.height);
  const Vector3d eye(target.x() + r * std::cos(start + u), target.y() + r * std::sin(start + u), h);
  return look_at(eye, target);
}

// Facing +y (the wall), phase phi in radians of the sweep.
Pose wall_pose(double phi, const PathOptions& o, const Vector3d& target, const Phases& ph) {
  const double d = o.distance_m + o.distance_variation_m * std::sin(2.0 * phi + ph.distance);
  const Vector3d eye = target + Vector3d(0.5 * o.sweep_m * std::sin(phi), -d,
                                         o.height_variation_m * std::sin(phi + ph.height));
  Eigen::Matrix3d R;
  R.col(0) = Vector3d::UnitX();
  R.col(1) = -Vector3d::UnitZ();
  R.col(2) = Vector3d::UnitY();
  const Vector3d sway(0.5 * o.sway_rad * std::sin(2.0 * phi + ph.sway_b),
                      o.sway_rad * std::sin(phi + ph.sway_a), 0.0);
  return make_pose(eye, R * so3_exp(sway));
}

// Looking down at the floor, phase phi in radians of the circle.
Pose floor_pose(double phi, const PathOptions& o, const Vector3d& target, const Phases& ph) {
  const double h = o.distance_m + o.distance_variation_m * std::sin(2.0 * phi + ph.distance);
  const Vector3d eye = target + Vector3d(0.5 * o.sweep_m * std::cos(phi),
                                         0.5 * o.sweep_m * std::sin(phi), h);
  const double heading = o.sway_rad * std::sin(phi + ph.sway_a);
  Eigen::Matrix3d R;
  R.col(0) = Vector3d(std::cos(heading), std::sin(heading), 0.0);
  R.col(2) = -Vector3d::UnitZ();
  R.col(1) = R.col(2).cross(R.col(0));
  const Vector3d tilt(0.5 * o.sway_rad * std::sin(2.0 * phi + ph.sway_b),
                      0.5 * o.sway_rad * std::cos(phi + ph.height), 0.0);
  return make_pose(eye, R * so3_exp(tilt));
}

// The base pose of path `name` at s = i / frames in [0, 1).
Pose base_pose(const std::string& name, double s, const PathOptions& o, const Vector3d& target,
               const Phases& ph) {
  const double phi = kTwoPi * o.speed * s;
  if (name == "orbit" || name == "object") return orbit_pose(phi, o, target, ph);
  if (name == "fast") {
    // Angular speed w(s) = w0 (1 + (g - 1) s): the angle is its integral.
    const double u = kTwoPi * o.speed * (s + 0.5 * (o.fast_growth - 1.0) * s * s);
    return orbit_pose(u, o, target, ph);
  }
  if (name == "wall") return wall_pose(phi, o, target, ph);
  return floor_pose(phi, o, target, ph);
}

}  // namespace

void PathOptions::check() const {
  const auto finite_nonneg = [](double v) { return std::isfinite(v) && v >= 0.0; };
  require(frames >= 1, "path options: frames must be >= 1");
  require(std::isfinite(fps) && fps > 0.0, "path options: fps must be > 0 (got {})", fps);
  require(std::isfinite(speed) && speed > 0.0, "path options: speed must be > 0 (got {})", speed);
  require(std::isfinite(distance_m) && distance_m > 0.0,
          "path options: distance_m must be > 0 (got {})", distance_m);
  require(finite_nonneg(distance_variation_m) && distance_variation_m < distance_m,
          "path options: distance_variation_m must be in [0, distance_m) (got {})",
          distance_variation_m);
  require(std::isfinite(height_m) && height_m > 0.0, "path options: height_m must be > 0 (got {})",
          height_m);
  require(finite_nonneg(height_variation_m) && height_variation_m < height_m,
          "path options: height_variation_m must be in [0, height_m) (got {})", height_variation_m);
  require(finite_nonneg(sweep_m), "path options: sweep_m must be >= 0 (got {})", sweep_m);
  require(finite_nonneg(sway_rad) && sway_rad <= 0.5,
          "path options: sway_rad must be in [0, 0.5] (got {})", sway_rad);
  require(finite_nonneg(jitter_translation_m) && finite_nonneg(jitter_rotation_rad),
          "path options: jitter amounts must be >= 0");
  require(std::isfinite(jitter_max_hz) && jitter_min_hz > 0.0 && jitter_min_hz <= jitter_max_hz,
          "path options: need 0 < jitter_min_hz <= jitter_max_hz (got {} and {})", jitter_min_hz,
          jitter_max_hz);
  require(std::isfinite(fast_growth) && fast_growth >= 1.0,
          "path options: fast_growth must be >= 1 (got {})", fast_growth);
  require(!target || target->allFinite(), "path options: target must be finite");
}

std::vector<std::string> path_names() { return {"orbit", "fast", "object", "wall", "floor"}; }

std::string scene_for_path(const std::string& name) {
  if (name == "orbit" || name == "fast") return "tabletop";
  if (name == "object" || name == "wall" || name == "floor") return name;
  throw InvalidArgument(
      fmt::format("unknown synth path '{}' (known: {})", name, fmt::join(path_names(), ", ")));
}

Pose look_at(const Vector3d& eye, const Vector3d& target) {
  const Vector3d z = (target - eye).normalized();
  const Vector3d x_raw = z.cross(Vector3d::UnitZ());
  require(x_raw.norm() > 1e-9, "look_at: the view direction must not be vertical");
  const Vector3d x = x_raw.normalized();
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return make_pose(eye, R);
}

Trajectory make_path(const std::string& name, const PathOptions& options) {
  const std::string scene = scene_for_path(name);  // validates the name
  options.check();
  const Vector3d target = options.target ? *options.target : make_scene(scene).center();
  std::mt19937_64 rng(options.seed);
  const Phases phases = draw_phases(rng);
  const Jitter jitter(options, rng);
  Trajectory path(options.frames);
  for (std::size_t i = 0; i < options.frames; ++i) {
    const double s = static_cast<double>(i) / static_cast<double>(options.frames);
    const double t_s = static_cast<double>(i) / options.fps;
    const Pose base = base_pose(name, s, options, target, phases);
    const Vector6d j = jitter.at(t_s);
    Pose T = base;
    T.linear() = base.linear() * so3_exp(j.head<3>());
    T.translation() += j.tail<3>();
    path[i] = {t_s, static_cast<std::int64_t>(i), T};
  }
  return path;
}

}  // namespace objscan::synth
