// Marching cubes of fused analytic scenes: accuracy, coverage, topology.
#include <cmath>
#include <unordered_map>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "analytic_scene.h"
#include "mesh_checks.h"
#include "objscan/core/parallel.h"
#include "objscan/tsdf/volume.h"

namespace objscan::tsdf {
namespace {

using testing::AnalyticScene;

const double kVoxel = TsdfOptions{}.voxel_size_m;

// Nearest-vertex queries on a uniform grid of cell `cell_m`.
class PointGrid {
 public:
  PointGrid(const std::vector<Eigen::Vector3f>& pts, double cell_m) : pts_(pts), cell_(cell_m) {
    for (std::size_t i = 0; i < pts.size(); ++i) cells_[key(pts[i].cast<double>())].push_back(i);
  }
  // Distance to the nearest point within one cell of p (infinity if none).
  double nearest(const Eigen::Vector3d& p) const {
    double best = INFINITY;
    const Eigen::Vector3i c = (p / cell_).array().floor().cast<int>();
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          auto it = cells_.find(pack(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == cells_.end()) continue;
          for (std::size_t i : it->second) best = std::min(best, (pts_[i].cast<double>() - p).norm());
        }
    return best;
  }

 private:
  static long long pack(const Eigen::Vector3i& c) {
    return (static_cast<long long>(c.x() + 100000) * 200001 + (c.y() + 100000)) * 200001 + (c.z() + 100000);
  }
  long long key(const Eigen::Vector3d& p) const { return pack((p / cell_).array().floor().cast<int>()); }
  const std::vector<Eigen::Vector3f>& pts_;
  double cell_;
  std::unordered_map<long long, std::vector<std::size_t>> cells_;
};

double rms_distance(const AnalyticScene& s, const std::vector<Eigen::Vector3f>& pts) {
  double sum = 0;
  for (const auto& p : pts) sum += std::pow(s.sdf(p.cast<double>()), 2);
  return std::sqrt(sum / static_cast<double>(pts.size()));
}

// Surface points of the scene seen by at least one of the views.
std::vector<Eigen::Vector3d> seen_surface_points(const AnalyticScene& s, const PinholeCamera& cam,
                                                 const std::vector<Pose>& poses, int stride) {
  std::vector<Eigen::Vector3d> pts;
  for (const Pose& pose : poses)
    for (int y = 0; y < cam.height; y += stride)
      for (int x = 0; x < cam.width; x += stride) {
        const Eigen::Vector3d d = (pose.linear() * cam.unproject<double>(x, y, 1.0)).normalized();
        const auto t = s.hit(pose.translation(), d, 3.0);
        if (t) pts.push_back(pose.translation() + *t * d);
      }
  return pts;
}

class MeshBall : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const testing::FusedBall& ball = testing::fused_ball();  // shared with raycast_test.cpp
    scene_ = &ball.scene;
    poses_ = &ball.poses;
    volume_ = &ball.volume;
    mesh_ = new TriangleMesh(volume_->extract_mesh());
  }
  static void TearDownTestSuite() { delete mesh_; }
  static const AnalyticScene* scene_;
  static const std::vector<Pose>* poses_;
  static const TsdfVolume* volume_;
  static TriangleMesh* mesh_;
};
const AnalyticScene* MeshBall::scene_ = nullptr;
const std::vector<Pose>* MeshBall::poses_ = nullptr;
const TsdfVolume* MeshBall::volume_ = nullptr;
TriangleMesh* MeshBall::mesh_ = nullptr;

TEST_F(MeshBall, VerticesLieOnTheTrueSurface) {
  ASSERT_GT(mesh_->vertices.size(), 10000u);
  mesh_->check();
  EXPECT_LT(rms_distance(*scene_, mesh_->vertices), 0.5 * kVoxel);
}

TEST_F(MeshBall, CoversEverySeenSurfacePoint) {
  const auto pts = seen_surface_points(*scene_, testing::test_camera(), *poses_, 7);
  ASSERT_GT(pts.size(), 10000u);
  const PointGrid grid(mesh_->vertices, 2 * kVoxel);
  std::size_t far = 0;
  for (const auto& p : pts) far += grid.nearest(p) > 2 * kVoxel;
  EXPECT_EQ(far, 0u) << "of " << pts.size() << " seen surface points";
}

TEST_F(MeshBall, HasNoDuplicateOrUnusedVerticesAndIsConsistentlyOriented) {
  EXPECT_EQ(testing::duplicate_vertices(*mesh_), 0u);
  EXPECT_EQ(testing::unreferenced_vertices(*mesh_), 0u);
  const testing::EdgeReport r = testing::check_edges(*mesh_);
  EXPECT_EQ(r.non_manifold, 0u);
  EXPECT_EQ(r.misoriented, 0u);
}

// Normals are checked where the surface is well observed (within 1.2 m of the
// ball; the floor beyond is only seen at grazing angles).
TEST_F(MeshBall, NormalsAndWindingPointOutOfTheSurface) {
  ASSERT_TRUE(mesh_->has_normals());
  ASSERT_TRUE(mesh_->has_colors());
  std::size_t good_normals = 0, near = 0, good_faces = 0;
  for (std::size_t i = 0; i < mesh_->vertices.size(); ++i) {
    if (mesh_->vertices[i].head<2>().norm() > 1.2f) continue;
    ++near;
    good_normals += mesh_->normals[i].dot(scene_->normal(mesh_->vertices[i].cast<double>()).cast<float>()) > 0.95f;
  }
  for (const auto& t : mesh_->triangles) {
    const Eigen::Vector3f a = mesh_->vertices[t[0]], b = mesh_->vertices[t[1]], c = mesh_->vertices[t[2]];
    const Eigen::Vector3f n = scene_->normal(((a + b + c) / 3).cast<double>()).cast<float>();
    good_faces += (b - a).cross(c - a).dot(n) >= 0;
  }
  EXPECT_GT(static_cast<double>(good_normals) / static_cast<double>(near), 0.99);
  EXPECT_GT(static_cast<double>(good_faces) / mesh_->triangles.size(), 0.999);
}

TEST_F(MeshBall, IsDeterministicAcrossThreadCounts) {
  TriangleMesh one;
  {
    ThreadLimit limit(1);
    one = volume_->extract_mesh();
  }
  EXPECT_EQ(one.vertices, mesh_->vertices);
  EXPECT_EQ(one.triangles, mesh_->triangles);
  EXPECT_EQ(one.colors, mesh_->colors);
}

TEST_F(MeshBall, PointCloudLiesOnTheSurface) {
  const PointCloud pc = volume_->extract_point_cloud();
  EXPECT_GE(pc.points.size(), mesh_->vertices.size());
  EXPECT_TRUE(pc.has_normals() && pc.has_colors());
  EXPECT_LT(rms_distance(*scene_, pc.points), 0.5 * kVoxel);
}

// A ball seen from all sides gives a closed surface: watertight, genus 0.
TEST(Mesh, ClosedObjectSeenFromAllSidesIsWatertight) {
  const Eigen::Vector3d c(0.0132, -0.0217, 0.25);
  const AnalyticScene scene = testing::ball(c, 0.15);
  TsdfVolume v;
  testing::fuse(v, scene, testing::test_camera(), testing::all_around(c, 0.7, 30));
  const TriangleMesh m = v.extract_mesh();
  const testing::EdgeReport r = testing::check_edges(m);
  EXPECT_EQ(r.boundary, 0u);
  EXPECT_EQ(r.non_manifold, 0u);
  EXPECT_EQ(r.misoriented, 0u);
  EXPECT_EQ(testing::euler_characteristic(m), 2);
  EXPECT_EQ(testing::duplicate_vertices(m), 0u);
  EXPECT_LT(rms_distance(scene, m.vertices), 0.5 * kVoxel);
}

TEST(Mesh, EmptyVolumeGivesAnEmptyMesh) {
  TsdfVolume v;
  const TriangleMesh m = v.extract_mesh();
  EXPECT_TRUE(m.vertices.empty());
  EXPECT_TRUE(m.triangles.empty());
  MeshOptions bad;
  bad.min_weight = -1;
  EXPECT_THROW(v.extract_mesh(bad), InvalidArgument);
}

}  // namespace
}  // namespace objscan::tsdf
