#include "objscan/posegraph/pose_graph_io.h"

#include <cmath>

#include "objscan/core/atomic_file.h"
#include "objscan/core/error.h"

namespace objscan::posegraph {

namespace {

constexpr const char* kFormat = "objscan-pose-graph";

nlohmann::json row_major(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) a.push_back(m(r, c));
  return a;
}

class Reader {
 public:
  explicit Reader(const std::string& source) : source_(source) {}

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw FormatError(source_ + ": " + where + ": " + what);
  }
  const nlohmann::json& field(const nlohmann::json& obj, const char* key, const std::string& where) const {
    if (!obj.is_object()) fail(where, "expected an object");
    const auto it = obj.find(key);
    if (it == obj.end()) fail(where, std::string("missing \"") + key + "\"");
    return *it;
  }
  // An n x n matrix from n*n numbers, row-major or column-major.
  template <int N>
  Eigen::Matrix<double, N, N> matrix(const nlohmann::json& a, const std::string& where, bool column_major) const {
    if (!a.is_array() || a.size() != N * N) fail(where, "expected an array of " + std::to_string(N * N) + " numbers");
    Eigen::Matrix<double, N, N> m;
    for (int k = 0; k < N * N; ++k) {
      if (!a[static_cast<std::size_t>(k)].is_number()) fail(where, "element " + std::to_string(k) + " is not a number");
      const double v = a[static_cast<std::size_t>(k)].get<double>();
      if (!std::isfinite(v)) fail(where, "element " + std::to_string(k) + " is not finite");
      if (column_major) m(k % N, k / N) = v;
      else m(k / N, k % N) = v;
    }
    return m;
  }
  // Open3D's files: the rotation is projected onto SO(3). objscan's own: kept
  // bit for bit (a round trip is exact), rejected unless orthonormal to 1e-6.
  Pose pose(const nlohmann::json& a, const std::string& where, bool open3d) const {
    const Eigen::Matrix4d m = matrix<4>(a, where, open3d);
    if (m.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) fail(where, "last row is not [0 0 0 1]");
    if (open3d) return pose_from_matrix(m);
    const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
    if (!(R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-6) || R.determinant() < 0)
      fail(where, "not a rigid transform (rotation block not orthonormal)");
    Pose p = Pose::Identity();
    p.matrix() = m;
    return p;
  }
  int integer(const nlohmann::json& v, const std::string& where) const {
    if (!v.is_number_integer()) fail(where, "expected an integer");
    return v.get<int>();
  }

 private:
  const std::string& source_;
};

// The "nodes" and "edges" arrays, each element read by the format's function
// (called with the element and where it is, e.g. "edges[3]").
template <typename ReadNode, typename ReadEdge>
PoseGraph read_arrays(const nlohmann::json& j, const Reader& rd, ReadNode read_node, ReadEdge read_edge) {
  PoseGraph g;
  const nlohmann::json& nodes = rd.field(j, "nodes", "nodes");
  const nlohmann::json& edges = rd.field(j, "edges", "edges");
  if (!nodes.is_array() || !edges.is_array()) rd.fail("nodes/edges", "expected arrays");
  for (std::size_t k = 0; k < nodes.size(); ++k) g.nodes.push_back(read_node(nodes[k], "nodes[" + std::to_string(k) + "]"));
  for (std::size_t k = 0; k < edges.size(); ++k) {
    PoseGraphEdge edge = read_edge(edges[k], "edges[" + std::to_string(k) + "]");
    edge.uncertain = edges[k].value("uncertain", false);
    edge.confidence = edges[k].value("confidence", 1.0);
    g.edges.push_back(edge);
  }
  return g;
}

PoseGraph from_objscan_json(const nlohmann::json& j, const Reader& rd) {
  if (rd.field(j, "version", "version") != 1) rd.fail("version", "unsupported version " + j["version"].dump());
  const auto node = [&](const nlohmann::json& n, const std::string& w) {
    return rd.pose(rd.field(n, "world_from_node", w), w + ".world_from_node", false);
  };
  const auto edge = [&](const nlohmann::json& e, const std::string& w) {
    PoseGraphEdge edge;
    edge.i = rd.integer(rd.field(e, "i", w), w + ".i");
    edge.j = rd.integer(rd.field(e, "j", w), w + ".j");
    edge.i_from_j = rd.pose(rd.field(e, "i_from_j", w), w + ".i_from_j", false);
    edge.information = rd.matrix<6>(rd.field(e, "information", w), w + ".information", false);
    return edge;
  };
  return read_arrays(j, rd, node, edge);
}

// Open3D's edge: target_node_id = i, source_node_id = j; its information
// matrix is brought to ours (pose_graph.h) by the adjoint of j_from_i.
PoseGraph from_open3d_json(const nlohmann::json& j, const Reader& rd) {
  const auto node = [&](const nlohmann::json& n, const std::string& w) {
    return rd.pose(rd.field(n, "pose", w), w + ".pose", true);
  };
  const auto edge = [&](const nlohmann::json& e, const std::string& w) {
    PoseGraphEdge edge;
    edge.i = rd.integer(rd.field(e, "target_node_id", w), w + ".target_node_id");
    edge.j = rd.integer(rd.field(e, "source_node_id", w), w + ".source_node_id");
    edge.i_from_j = rd.pose(rd.field(e, "transformation", w), w + ".transformation", true);
    const Matrix6d info = rd.matrix<6>(rd.field(e, "information", w), w + ".information", true);
    const Matrix6d ad_inv = se3_adjoint(edge.i_from_j.inverse());
    const Matrix6d m = ad_inv.transpose() * (0.5 * (info + info.transpose())) * ad_inv;
    edge.information = 0.5 * (m + m.transpose());
    return edge;
  };
  return read_arrays(j, rd, node, edge);
}

}  // namespace

nlohmann::json to_json(const PoseGraph& graph) {
  nlohmann::json j;
  j["format"] = kFormat;
  j["version"] = 1;
  nlohmann::json nodes = nlohmann::json::array();
  for (const Pose& p : graph.nodes) nodes.push_back({{"world_from_node", row_major(p.matrix())}});
  nlohmann::json edges = nlohmann::json::array();
  for (const PoseGraphEdge& e : graph.edges)
    edges.push_back({{"i", e.i},
                     {"j", e.j},
                     {"i_from_j", row_major(e.i_from_j.matrix())},
                     {"information", row_major(e.information)},
                     {"uncertain", e.uncertain},
                     {"confidence", e.confidence}});
  j["nodes"] = std::move(nodes);
  j["edges"] = std::move(edges);
  return j;
}

PoseGraph pose_graph_from_json(const nlohmann::json& j, const std::string& source) {
  const Reader rd(source);
  if (!j.is_object()) rd.fail("top level", "expected an object");
  PoseGraph g;
  try {
    if (j.contains("class_name") && j["class_name"] == "PoseGraph") g = from_open3d_json(j, rd);
    else if (j.value("format", std::string()) == kFormat) g = from_objscan_json(j, rd);
    else rd.fail("top level", std::string("neither \"format\": \"") + kFormat + "\" nor Open3D's PoseGraph");
    g.check();
  } catch (const nlohmann::json::exception& e) {
    rd.fail("json", e.what());
  } catch (const InvalidArgument& e) {
    rd.fail("graph", e.what());
  }
  return g;
}

void write_pose_graph(const std::filesystem::path& path, const PoseGraph& graph) {
  write_file_atomic(path, to_json(graph).dump(1) + "\n");
}

PoseGraph read_pose_graph(const std::filesystem::path& path) {
  const std::string text = read_file(path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for a number too large
    throw_for_file(path.string(), "not valid JSON: {}", e.what());
  }
  return pose_graph_from_json(j, path.string());
}

}  // namespace objscan::posegraph
