#include "objscan/posegraph/g2o_io.h"

#include <charconv>
#include <cmath>
#include <string>
#include <string_view>
#include <unordered_map>

#include <Eigen/Eigenvalues>

#include "objscan/core/atomic_file.h"
#include "objscan/core/error.h"

namespace objscan::posegraph {

Matrix6d information_from_g2o(const Matrix6d& tq_information, const Pose& i_from_j, G2oConvention convention) {
  // M maps the right-perturbation twist delta = [omega; v] to the error g2o's matrix refers to.
  Matrix6d M = Matrix6d::Zero();
  if (convention == G2oConvention::g2o) {
    M.topRightCorner<3, 3>().setIdentity();             // t ~ v
    M.bottomLeftCorner<3, 3>() = 0.5 * Eigen::Matrix3d::Identity();  // qvec ~ omega / 2
  } else {
    const Eigen::Matrix3d R = i_from_j.linear();
    M.topRightCorner<3, 3>() = R;    // dp ~ R_Z v
    M.bottomLeftCorner<3, 3>() = -R; // 2 vec(q_Z q_est^*) ~ -R_Z omega
  }
  const Matrix6d delta_info = M.transpose() * tq_information * M;
  const Matrix6d ad_inv = se3_adjoint(i_from_j.inverse());
  const Matrix6d out = ad_inv.transpose() * delta_info * ad_inv;
  return 0.5 * (out + out.transpose());
}

namespace {

struct Record {
  std::string_view tag;
  std::vector<std::string_view> fields;
};

Record split(std::string_view line) {
  Record r;
  std::size_t p = 0;
  bool first = true;
  while (p < line.size()) {
    while (p < line.size() && (line[p] == ' ' || line[p] == '\t' || line[p] == '\r')) ++p;
    if (p >= line.size()) break;
    std::size_t q = p;
    while (q < line.size() && line[q] != ' ' && line[q] != '\t' && line[q] != '\r') ++q;
    if (first) r.tag = line.substr(p, q - p), first = false;
    else r.fields.push_back(line.substr(p, q - p));
    p = q;
  }
  return r;
}

class Parser {
 public:
  Parser(const std::filesystem::path& path, std::size_t line) : path_(path), line_(line) {}

  // 's' (appended piecewise: GCC 12 -O3 gives a false -Wrestrict for "'" + std::string(s)).
  static std::string quoted(std::string_view s) {
    std::string q(1, '\'');
    q.append(s);
    q.push_back('\'');
    return q;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw FormatError(path_.string() + ":" + std::to_string(line_) + ": " + what);
  }
  void expect_count(const Record& r, std::size_t n) const {
    if (r.fields.size() != n)
      fail(std::string(r.tag) + " needs " + std::to_string(n) + " fields, got " + std::to_string(r.fields.size()));
  }
  long long id(std::string_view s) const {
    long long v = 0;
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || p != s.data() + s.size()) fail(quoted(s) + " is not a vertex id");
    return v;
  }
  double number(std::string_view s) const {
    double v = 0;
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v))
      fail(quoted(s) + " is not a finite number");
    return v;
  }
  // x y z qx qy qz qw starting at fields[at].
  Pose pose(const Record& r, std::size_t at) const {
    double v[7];
    for (std::size_t k = 0; k < 7; ++k) v[k] = number(r.fields[at + k]);
    const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
    if (!(q.norm() > 1e-6)) fail("quaternion of (near) zero norm");
    return pose_from_tq(Eigen::Vector3d(v[0], v[1], v[2]), q);
  }

 private:
  const std::filesystem::path& path_;
  std::size_t line_;
};

// Projects M onto the PSD cone if it has a clearly negative eigenvalue; true if it did.
bool make_psd(Matrix6d& M) {
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(M);
  Vector6d d = eig.eigenvalues();
  if (d.minCoeff() >= -1e-9 * std::max(1.0, d.cwiseAbs().maxCoeff())) return false;
  d = d.cwiseMax(0.0);
  M = eig.eigenvectors() * d.asDiagonal() * eig.eigenvectors().transpose();
  M = 0.5 * (M + M.transpose());
  return true;
}

struct RawEdge {
  long long a, b;
  Pose z;
  Matrix6d info;
  std::size_t line;
};

}  // namespace

G2oGraph read_g2o(const std::filesystem::path& path, const G2oReadOptions& options) {
  const std::string text = read_file(path);
  G2oGraph out;
  std::unordered_map<long long, int> index_of;
  std::vector<RawEdge> edges;
  std::vector<std::pair<long long, std::size_t>> fixes;
  std::size_t line_no = 0, pos = 0;
  while (pos < text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    const std::string_view line(text.data() + pos, end - pos);
    pos = end + 1, ++line_no;
    const Record r = split(line);
    if (r.tag.empty() || r.tag[0] == '#') continue;
    const Parser p(path, line_no);
    if (r.tag == "VERTEX_SE3:QUAT") {
      p.expect_count(r, 8);
      const long long id = p.id(r.fields[0]);
      if (!index_of.emplace(id, static_cast<int>(out.graph.nodes.size())).second)
        p.fail("vertex " + std::to_string(id) + " defined twice");
      out.graph.nodes.push_back(p.pose(r, 1));
      out.vertex_ids.push_back(id);
    } else if (r.tag == "EDGE_SE3:QUAT") {
      p.expect_count(r, 30);
      RawEdge e{p.id(r.fields[0]), p.id(r.fields[1]), p.pose(r, 2), Matrix6d::Zero(), line_no};
      std::size_t f = 9;
      for (int row = 0; row < 6; ++row)
        for (int col = row; col < 6; ++col) e.info(row, col) = e.info(col, row) = p.number(r.fields[f++]);
      if (e.a == e.b) p.fail("edge connects vertex " + std::to_string(e.a) + " to itself");
      if (make_psd(e.info)) {
        if (options.reject_indefinite_information) p.fail("information matrix is not positive semi-definite");
        ++out.projected_information;
      }
      edges.push_back(e);
    } else if (r.tag == "FIX") {
      for (const std::string_view f : r.fields) fixes.emplace_back(p.id(f), line_no);
    } else if (r.tag == "VERTEX_SE2" || r.tag == "EDGE_SE2") {
      p.fail("2-D record " + std::string(r.tag) + ": only 3-D graphs (VERTEX_SE3:QUAT) are supported");
    } else {
      p.fail("unsupported record '" + std::string(r.tag) + "' (expected VERTEX_SE3:QUAT, EDGE_SE3:QUAT or FIX)");
    }
  }
  auto node = [&](long long id, std::size_t line) {
    const auto it = index_of.find(id);
    if (it == index_of.end()) Parser(path, line).fail("vertex " + std::to_string(id) + " is not defined");
    return it->second;
  };
  out.graph.edges.reserve(edges.size());
  for (const RawEdge& e : edges) {
    PoseGraphEdge edge;
    edge.i = node(e.a, e.line);
    edge.j = node(e.b, e.line);
    edge.i_from_j = e.z;
    edge.information = information_from_g2o(e.info, e.z, options.convention);
    edge.uncertain = options.loop_closure_if_not_consecutive && std::abs(e.b - e.a) != 1;
    out.graph.edges.push_back(edge);
  }
  for (const auto& [id, line] : fixes) out.fixed_nodes.push_back(node(id, line));
  if (out.graph.nodes.empty()) throw_for_file(path.string(), "no VERTEX_SE3:QUAT record");
  return out;
}

}  // namespace objscan::posegraph
