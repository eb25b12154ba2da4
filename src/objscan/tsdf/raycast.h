// What a raycast of the TSDF returns: the model seen from a pose (KinectFusion
// sec. 3.5), as a tracker uses it (projective data association against a
// frame) and as a preview renderer shows it.
//
// Per pixel (u, v) of the camera: the first zero crossing from + to - along
// the ray, found by marching from the first block that may hold surface
// (raycast_bins.h), skipping empty and free-space blocks whole, stepping by the
// tsdf's distance (with secant predictions) in front of the surface and by
// trilinear samples near it, then refining the crossing by the secant method.
// Normals are the gradient of the trilinear interpolant at the hit, colours
// trilinear. Pixels without a crossing have depth 0 and zero vertex / normal /
// colour.
//
// raycast_near (the tracker's model, volume.h) knows roughly where each ray
// meets the surface, from the depth image just integrated at that pose: no
// bins; each ray searches [min - sdf_trunc, max + sdf_trunc] of the depths in
// its pixel's footprint, starting with trilinear samples just short of the
// footprint's centre depth, and marches its whole range through the hash
// where that band holds no crossing. A ray whose footprint saw nothing
// searches the depth range of its 8 neighbours' footprints, widened by that
// range's own spread and sdf_trunc, and finds nothing if they saw nothing
// either: the tracker matches the next frame's points, which rarely fall
// where the last frame saw nothing around.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "objscan/core/image.h"
#include "objscan/tsdf/raycast_bins.h"

namespace objscan::tsdf {

namespace detail {
// The depths a depth image saw in one pixel's footprint (raycast_near).
struct FootprintDepths {
  float dmin = 0.0f, dmax = 0.0f;  // dmax = 0: nothing seen
  float dmid = 0.0f;               // at the footprint's centre (dmin where that is invalid)
};
}  // namespace detail

struct RaycastMaps {
  ImageF depth_m;                           // depth along the optical axis; 0 = no surface
  Image<Eigen::Vector3f> vertex_in_camera;  // the surface point in the camera frame
  Image<Eigen::Vector3f> normal_in_camera;  // unit outward normal (TSDF gradient), camera frame
  ImageRgb8 color;                          // interpolated voxel colour

  // Scratch of the raycast (the visible blocks binned into image tiles),
  // kept here so that repeated raycasts allocate nothing.
  detail::TileBins bins;
  std::vector<detail::FootprintDepths> footprints;  // raycast_near's, per pixel
};

// The fraction of pixels of `maps` with a surface.
double hit_fraction(const RaycastMaps& maps);

}  // namespace objscan::tsdf
