// The object's region: what a stationary object scan is about. The operator
// walks around the object looking at it, so the cameras' optical axes meet
// near it; everything fused far from there (the floor out to the depth
// limit, the room behind) is incidental, noisy at grazing angles, and not
// what inspection should judge. The region is a sphere about the point
// nearest to all optical axes (least squares), of radius radius_factor
// times the median distance of the cameras from it. Where the axes do not
// meet in front of (90% of) the cameras (a sweep along a wall, a room seen
// from its middle) there is no object to single out: no region.
#pragma once

#include <Eigen/Core>

#include "objscan/core/geometry.h"
#include "objscan/core/trajectory.h"

namespace objscan::inspect {

struct Region {
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();
  float radius_m = 0.0f;   // 0: no region (everything is inside)
  bool converged = false;  // the optical axes meet in front of the cameras (else no region)
  bool contains(const Eigen::Vector3f& p) const {
    return radius_m <= 0.0f || (p - centre).squaredNorm() <= radius_m * radius_m;
  }
};

// The point nearest to every camera's optical axis, least squares:
// sum_i (I - d_i d_i^T)(x - c_i) = 0; and the smallest eigenvalue of the
// mean of the projectors (I - d_i d_i^T): near 0 where the axes are nearly
// parallel and the point is poorly defined along them. Needs a trajectory.
struct AxesMeet {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  double min_eigenvalue = 0.0;
};
AxesMeet where_axes_meet(const Trajectory& trajectory);

// From the trajectory; an empty trajectory gives no region.
Region object_region(const Trajectory& trajectory, double radius_factor);

// The triangles with all three corners in the region, with their vertices (re-indexed).
TriangleMesh crop(const TriangleMesh& mesh, const Region& region);

}  // namespace objscan::inspect
