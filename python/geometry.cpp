// Meshes, point clouds and trajectories: NumPy views of objscan's own
// (vertices, triangles, colours, normals), PLY and trajectory files, and
// to_open3d() where Open3D is installed.
#include "geometry.h"

#include <memory>
#include <string>

#include <fmt/format.h>
#include <pybind11/stl.h>

#include "arrays.h"
#include "bindings.h"
#include "objscan/eval/ground_truth.h"
#include "objscan/io/ply.h"
#include "objscan/io/trajectory_io.h"

namespace objscan::python {

namespace {

py::module_ open3d() {
  try {
    return py::module_::import("open3d");
  } catch (const py::error_already_set&) {
    throw py::import_error("to_open3d() needs Open3D (Debian: python3-open3d)");
  }
}

// float32 n x 3 to Open3D's Vector3dVector (float64).
py::object vector3d(const py::module_& o3d, const py::array& a) {
  return o3d.attr("utility").attr("Vector3dVector")(a.attr("astype")("float64"));
}

py::object colors01(const py::module_& o3d, const py::array& rgb8) {
  return o3d.attr("utility").attr("Vector3dVector")(rgb8.attr("astype")("float64").attr("__truediv__")(255.0));
}

py::array mesh_vertices(py::object self) {
  const auto& m = self.cast<const TriangleMesh&>();
  return view_items<float, 3>(m.vertices, self);
}

py::object optional_items_f(py::object self, const std::vector<Eigen::Vector3f>& items, std::size_t n) {
  if (items.size() != n || items.empty()) return py::none();
  return view_items<float, 3>(items, self);
}

py::object optional_colors(py::object self, const std::vector<Rgb8>& colors, std::size_t n) {
  if (colors.size() != n || colors.empty()) return py::none();
  return view_items<std::uint8_t, 3>(colors, self);
}

py::object mesh_to_open3d(py::object self) {
  const auto& m = self.cast<const TriangleMesh&>();
  const py::module_ o3d = open3d();
  py::object out = o3d.attr("geometry").attr("TriangleMesh")();
  out.attr("vertices") = vector3d(o3d, mesh_vertices(self));
  out.attr("triangles") = o3d.attr("utility").attr("Vector3iVector")(view_items<int, 3>(m.triangles, self));
  if (m.has_colors()) out.attr("vertex_colors") = colors01(o3d, view_items<std::uint8_t, 3>(m.colors, self));
  if (m.has_normals()) out.attr("vertex_normals") = vector3d(o3d, view_items<float, 3>(m.normals, self));
  return out;
}

py::object cloud_to_open3d(py::object self) {
  const auto& c = self.cast<const PointCloud&>();
  const py::module_ o3d = open3d();
  py::object out = o3d.attr("geometry").attr("PointCloud")();
  out.attr("points") = vector3d(o3d, view_items<float, 3>(c.points, self));
  if (c.has_colors()) out.attr("colors") = colors01(o3d, view_items<std::uint8_t, 3>(c.colors, self));
  if (c.has_normals()) out.attr("normals") = vector3d(o3d, view_items<float, 3>(c.normals, self));
  return out;
}

// What meshes and clouds share: per-point colours and normals (views, or
// None), write(path) as PLY, len() = the number of points.
template <typename T>
void bind_points(py::class_<T, std::shared_ptr<T>>& cls, std::vector<Eigen::Vector3f> T::*points, const char* noun) {
  cls.def_property_readonly(
         "colors",
         [points](py::object self) {
           const T& g = self.cast<const T&>();
           return optional_colors(self, g.colors, (g.*points).size());
         },
         fmt::format("uint8 array (n, 3): RGB per {}, or None", noun).c_str())
      .def_property_readonly(
          "normals",
          [points](py::object self) {
            const T& g = self.cast<const T&>();
            return optional_items_f(self, g.normals, (g.*points).size());
          },
          fmt::format("float32 array (n, 3): unit normal per {}, or None", noun).c_str())
      .def(
          "write", [](const T& g, py::handle path) { io::write_ply(path_string(path, "path"), g); }, py::arg("path"),
          "Writes it as binary PLY (atomically: a complete file or none).")
      .def(
          "__len__", [points](const T& g) { return (g.*points).size(); },
          fmt::format("The number of {}s.", noun).c_str());
}

py::array poses_array(const Trajectory& t) {
  py::array_t<double> out({t.size(), std::size_t{4}, std::size_t{4}});
  auto a = out.mutable_unchecked<3>();
  for (std::size_t i = 0; i < t.size(); ++i) {
    const Eigen::Matrix4d m = t[i].world_from_camera.matrix();
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) a(i, r, c) = m(r, c);
  }
  return out;
}

}  // namespace

void register_geometry(py::module_& m) {
  py::class_<TriangleMesh, std::shared_ptr<TriangleMesh>> mesh(m, "Mesh",
                                                               R"(A triangle mesh (vertices, triangles, per-vertex
colours and normals) whose arrays are NumPy views of objscan's own buffers
(no copy; they live as long as any view of them).)");
  bind_points(mesh, &TriangleMesh::vertices, "vertex");
  mesh.def_property_readonly("vertices", &mesh_vertices, "float32 array (n, 3): vertex positions, metres")
      .def_property_readonly(
          "triangles",
          [](py::object self) { return view_items<int, 3>(self.cast<const TriangleMesh&>().triangles, self); },
          "int32 array (m, 3): vertex indices of each triangle")
      .def("to_open3d", &mesh_to_open3d,
           "The mesh as an open3d.geometry.TriangleMesh (needs Open3D; ImportError without it).")
      .def("__repr__", [](const TriangleMesh& mesh) {
        return fmt::format("<objscan.Mesh: {} vertices, {} triangles>", mesh.vertices.size(), mesh.triangles.size());
      });

  py::class_<PointCloud, std::shared_ptr<PointCloud>> cloud(m, "PointCloud",
                                                            R"(A point cloud (points, per-point colours and
normals) whose arrays are NumPy views of objscan's own buffers.)");
  bind_points(cloud, &PointCloud::points, "point");
  cloud
      .def_property_readonly(
          "points", [](py::object self) { return view_items<float, 3>(self.cast<const PointCloud&>().points, self); },
          "float32 array (n, 3): positions, metres")
      .def("to_open3d", &cloud_to_open3d, "The cloud as an open3d.geometry.PointCloud (needs Open3D).")
      .def("__repr__",
           [](const PointCloud& c) { return fmt::format("<objscan.PointCloud: {} points>", c.points.size()); });

  py::class_<TrajectoryData, std::shared_ptr<TrajectoryData>>(m, "Trajectory", R"(Camera poses world_from_camera, each
with its frame number and time (a reconstruction's, a trajectory file's, or a
scan's ground truth).)")
      .def_property_readonly(
          "poses", [](const TrajectoryData& t) { return poses_array(t.poses); },
          "float64 array (n, 4, 4): world_from_camera of each pose")
      .def_property_readonly(
          "positions",
          [](const TrajectoryData& t) {
            py::array_t<double> out({t.poses.size(), std::size_t{3}});
            auto a = out.mutable_unchecked<2>();
            for (std::size_t i = 0; i < t.poses.size(); ++i)
              for (int k = 0; k < 3; ++k) a(i, k) = t.poses[i].world_from_camera.translation()(k);
            return out;
          },
          "float64 array (n, 3): camera centres, metres")
      .def_property_readonly(
          "timestamps",
          [](const TrajectoryData& t) {
            py::array_t<double> out(t.poses.size());
            for (std::size_t i = 0; i < t.poses.size(); ++i) out.mutable_at(i) = t.poses[i].timestamp_s;
            return out;
          },
          "float64 array (n,): capture times, s (the frame numbers where the scan has no times)")
      .def_property_readonly(
          "indices",
          [](const TrajectoryData& t) {
            py::array_t<std::int64_t> out(t.poses.size());
            for (std::size_t i = 0; i < t.poses.size(); ++i) out.mutable_at(i) = t.poses[i].index;
            return out;
          },
          "int64 array (n,): the scan's frame number of each pose")
      .def(
          "write",
          [](const TrajectoryData& t, py::handle path) { io::write_trajectory(path_string(path, "path"), t.poses); },
          py::arg("path"), "Writes the trajectory: TUM for .txt, Redwood/Open3D .log for .log.")
      .def(
          "__len__", [](const TrajectoryData& t) { return t.poses.size(); }, "The number of poses.")
      .def("__repr__",
           [](const TrajectoryData& t) { return fmt::format("<objscan.Trajectory: {} poses>", t.poses.size()); });

  m.def(
      "read_mesh",
      [](py::handle path) { return std::make_shared<TriangleMesh>(io::read_ply_mesh(path_string(path, "path"))); },
      py::arg("path"), "Reads a PLY mesh (ASCII or binary; a point cloud file gives a mesh without triangles).");
  m.def(
      "read_point_cloud",
      [](py::handle path) { return std::make_shared<PointCloud>(io::read_ply_point_cloud(path_string(path, "path"))); },
      py::arg("path"), "Reads a PLY point cloud (faces, if any, are ignored).");
  m.def(
      "read_trajectory",
      [](py::handle path) {
        return std::make_shared<TrajectoryData>(
            TrajectoryData{eval::read_trajectory_or_scan(path_string(path, "path"))});
      },
      py::arg("path"), R"(Reads a trajectory: a TUM or Redwood .log file, or a scan's own ground truth
(a TUM or 7-Scenes folder, a Redwood zip with its .gt.log, a .sens file, ...).)");
}

}  // namespace objscan::python
