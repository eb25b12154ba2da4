// A tiny analytic scene for the tsdf tests that do not need the synth module:
// spheres and an optional floor plane z = floor_z, rendered exactly (ray
// intersection in closed form), with a smooth colour pattern and an exact
// signed distance near the surface.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "objscan/core/camera.h"
#include "objscan/core/frame.h"
#include "objscan/core/se3.h"
#include "objscan/tsdf/volume.h"

namespace objscan::tsdf::testing {

struct Sphere {
  Eigen::Vector3d center;
  double radius_m;
};

struct AnalyticScene {
  std::vector<Sphere> spheres;
  std::optional<double> floor_z;  // the plane z = floor_z, solid below

  // Signed distance (exact outside the union; near a surface, exact).
  double sdf(const Eigen::Vector3d& p) const;
  // Outward unit normal of the nearest surface.
  Eigen::Vector3d normal(const Eigen::Vector3d& p) const;
  // First hit distance along a unit ray, if any within (0, t_max).
  std::optional<double> hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max = 100.0) const;
  // A colour that varies smoothly over the surface.
  static Rgb8 color(const Eigen::Vector3d& p);
  // Renders depth (z along the optical axis, 0 where nothing is hit within
  // depth_max_m) and colour.
  RgbdFrame render(const PinholeCamera& camera, const Pose& world_from_camera, double depth_max_m = 10.0) const;
};

// A camera at `eye` looking at `target`, z of the world roughly up in the image.
Pose look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target);

// n poses on a circle of radius r at height h around target, looking at it.
std::vector<Pose> orbit(const Eigen::Vector3d& target, double radius_m, double height_m, int n);

// Poses spread over the whole sphere of radius r around target (a Fibonacci
// sphere), for closed objects seen from all sides.
std::vector<Pose> all_around(const Eigen::Vector3d& target, double radius_m, int n);

// A small camera (fewer pixels for fast tests, same field of view as the Carmine).
PinholeCamera test_camera(double scale = 0.5);

// A ball of radius 0.2 m resting 5 cm above a floor (z = 0), off the voxel grid.
AnalyticScene ball_on_floor();
// The same ball alone, centred at `center`, of radius r.
AnalyticScene ball(const Eigen::Vector3d& center, double radius_m);

// The largest cosine between the normal at surface point s and the direction
// to a camera that sees s (in its image, not occluded); 0 if none sees it.
double best_view_cosine(const AnalyticScene& scene, const PinholeCamera& camera, const std::vector<Pose>& poses,
                        const Eigen::Vector3d& s);

// Renders and fuses every pose into `volume`.
void fuse(TsdfVolume& volume, const AnalyticScene& scene, const PinholeCamera& camera, const std::vector<Pose>& poses);

// ball_on_floor() fused with default options from a 24-view orbit at
// test_camera(): built on first use and shared by the test suites of one run.
struct FusedBall {
  AnalyticScene scene;
  std::vector<Pose> poses;
  TsdfVolume volume;
};
const FusedBall& fused_ball();

}  // namespace objscan::tsdf::testing
