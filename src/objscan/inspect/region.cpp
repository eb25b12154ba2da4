#include "objscan/inspect/region.h"

#include <algorithm>
#include <vector>

#include <Eigen/Dense>

namespace objscan::inspect {

AxesMeet where_axes_meet(const Trajectory& t) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const StampedPose& p : t) {
    const Eigen::Vector3d d = p.world_from_camera.linear().col(2), c = p.world_from_camera.translation();
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - d * d.transpose();
    A += P;
    b += P * c;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(A / double(t.size()));
  return {A.ldlt().solve(b), eig.eigenvalues().minCoeff()};
}

Region object_region(const Trajectory& t, double radius_factor) {
  Region r;
  if (t.empty()) return r;
  const AxesMeet meet = where_axes_meet(t);
  // Axes in one direction only (a sweep along a wall) leave the projectors' sum singular along it.
  if (meet.min_eigenvalue <= 0.05) return r;
  const Eigen::Vector3d& centre = meet.point;
  // An object scan looks at its object: the point is in front of (nearly) every camera. Cameras
  // looking out from the middle of a room meet, in the least-squares sense, behind some of them.
  std::size_t in_front = 0;
  for (const StampedPose& p : t) in_front += (p.world_from_camera.inverse() * centre).z() > 0.2 ? 1 : 0;
  if (double(in_front) < 0.9 * double(t.size())) return r;
  std::vector<double> distance;
  for (const StampedPose& p : t) distance.push_back((p.world_from_camera.translation() - centre).norm());
  const auto mid = distance.begin() + static_cast<std::ptrdiff_t>(distance.size() / 2);
  std::nth_element(distance.begin(), mid, distance.end());
  r.converged = true;
  r.centre = centre.cast<float>();
  r.radius_m = static_cast<float>(std::clamp(radius_factor * *mid, 0.1, 10.0));
  return r;
}

TriangleMesh crop(const TriangleMesh& m, const Region& region) {
  if (region.radius_m <= 0.0f) return m;
  std::vector<int> index(m.vertices.size(), -1);
  TriangleMesh out;
  const bool normals = m.has_normals(), colors = m.has_colors();
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    if (!region.contains(m.vertices[i])) continue;
    index[i] = static_cast<int>(out.vertices.size());
    out.vertices.push_back(m.vertices[i]);
    if (normals) out.normals.push_back(m.normals[i]);
    if (colors) out.colors.push_back(m.colors[i]);
  }
  for (const Eigen::Vector3i& t : m.triangles) {
    const Eigen::Vector3i k(index[static_cast<std::size_t>(t[0])], index[static_cast<std::size_t>(t[1])],
                            index[static_cast<std::size_t>(t[2])]);
    if (k.minCoeff() >= 0) out.triangles.push_back(k);
  }
  return out;
}

}  // namespace objscan::inspect
