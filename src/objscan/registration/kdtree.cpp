#include "objscan/registration/kdtree.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <nanoflann.hpp>

#include "objscan/core/error.h"

namespace objscan::registration {

namespace {

struct PointAdaptor {
  std::vector<Eigen::Vector3f> points;
  std::size_t kdtree_get_point_count() const { return points.size(); }
  float kdtree_get_pt(std::size_t i, std::size_t d) const { return points[i][static_cast<Eigen::Index>(d)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

struct FeatureAdaptor {
  const Eigen::MatrixXf* m = nullptr;
  std::size_t kdtree_get_point_count() const { return static_cast<std::size_t>(m->cols()); }
  float kdtree_get_pt(std::size_t i, std::size_t d) const {
    return (*m)(static_cast<Eigen::Index>(d), static_cast<Eigen::Index>(i));
  }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

// A k-nearest result set that only accepts points closer than a radius:
// nanoflann prunes with worstDist(), which starts at radius^2.
class RadiusKnnResultSet {
 public:
  using DistanceType = float;
  using IndexType = std::uint32_t;
  RadiusKnnResultSet(std::size_t capacity, float radius2, IndexType* idx, float* dist)
      : idx_(idx), dist_(dist), capacity_(capacity) {
    dist_[capacity_ - 1] = radius2;
  }
  std::size_t size() const { return count_; }
  bool full() const { return count_ == capacity_; }
  bool addPoint(float d, IndexType index) {
    std::size_t i = count_;
    for (; i > 0 && dist_[i - 1] > d; --i) {
      if (i < capacity_) {
        dist_[i] = dist_[i - 1];
        idx_[i] = idx_[i - 1];
      }
    }
    if (i < capacity_) {
      dist_[i] = d;
      idx_[i] = index;
    }
    if (count_ < capacity_) ++count_;
    return true;
  }
  float worstDist() const { return dist_[capacity_ - 1]; }

 private:
  IndexType* idx_;
  float* dist_;
  std::size_t capacity_;
  std::size_t count_ = 0;
};

// The nearest column by (distance, caller's index): of equally near
// columns the lowest index, whatever the tree's visiting order. Seeded with
// a candidate and its distance, nanoflann prunes with that bound from the
// start (it prunes with worstDist()) and the answer is the same.
class NearestResultSet {
 public:
  using DistanceType = float;
  using IndexType = std::uint32_t;
  NearestResultSet(float dist, std::uint32_t index, const std::vector<std::uint32_t>& order)
      : order_(order), dist_(dist), index_(index), worst_(accept_up_to(dist)) {}
  std::size_t size() const { return 1; }
  bool full() const { return true; }
  bool addPoint(float d, std::uint32_t slot) {
    const std::uint32_t i = order_[slot];
    if (d < dist_ || (d == dist_ && i < index_)) dist_ = d, index_ = i, worst_ = accept_up_to(d);
    return true;
  }
  float worstDist() const { return worst_; }
  std::uint32_t index() const { return index_; }

 private:
  // nanoflann adds a point only if its distance is < worstDist(): admit ties.
  static float accept_up_to(float d) { return std::nextafter(d, std::numeric_limits<float>::infinity()); }
  const std::vector<std::uint32_t>& order_;
  float dist_;
  std::uint32_t index_;
  float worst_;
};

// Leaf size of the feature tree: its distance is vectorised, so big leaves
// (fewer levels to build and descend) measured fastest for 3-9k features.
constexpr std::size_t kFeatureLeafSize = 32;

// Stops the search at the first point closer than the radius.
class AnyWithinResultSet {
 public:
  using DistanceType = float;
  using IndexType = std::uint32_t;
  explicit AnyWithinResultSet(float radius2) : radius2_(radius2) {}
  std::size_t size() const { return found_ ? 1 : 0; }
  bool full() const { return true; }
  bool addPoint(float, std::uint32_t) {
    found_ = true;
    return false;  // enough: nanoflann stops searching
  }
  float worstDist() const { return radius2_; }
  bool found() const { return found_; }

 private:
  float radius2_;
  bool found_ = false;
};

// Up to this many neighbours the hybrid search keeps a bounded k-NN set;
// beyond, it collects the radius and selects (FPFH's 100 of ~100).
constexpr int kSmallK = 48;

using PointTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointAdaptor>, PointAdaptor, 3, std::uint32_t>;

// Squared L2 distance of a query to a stored column, vectorised by Eigen
// (nanoflann's L2_Adaptor is a scalar loop; columns are contiguous).
struct FeatureL2 {
  using ElementType = float;
  using DistanceType = float;
  const FeatureAdaptor& data_source;
  explicit FeatureL2(const FeatureAdaptor& d) : data_source(d) {}
  float evalMetric(const float* a, std::uint32_t b, std::size_t) const {
    using Column = Eigen::Matrix<float, 33, 1>;
    return (Eigen::Map<const Column>(a) - Eigen::Map<const Column>(data_source.m->data() + std::size_t{33} * b))
        .squaredNorm();
  }
  template <class U, class V>
  float accum_dist(U a, V b, std::size_t) const {
    return (a - b) * (a - b);
  }
};

using FeatTree = nanoflann::KDTreeSingleIndexAdaptor<FeatureL2, FeatureAdaptor, 33, std::uint32_t>;

// After the build, the points are stored in the tree's leaf order (each
// leaf's points contiguous, neighbouring leaves near each other), so leaf
// scans read consecutive memory; order[k] maps slot k back to the caller's
// index. The tree's structure and visiting order are unchanged (nanoflann
// 1.4 reads points through its public index array vAcc, set to identity).
template <class Tree, class Permute>
std::vector<std::uint32_t> store_in_leaf_order(Tree& tree, Permute&& permute) {
  std::vector<std::uint32_t> order(tree.vAcc.begin(), tree.vAcc.end());
  permute(order);
  for (std::size_t k = 0; k < tree.vAcc.size(); ++k) tree.vAcc[k] = static_cast<std::uint32_t>(k);
  return order;
}

}  // namespace

struct KdTree::Impl {
  Impl(std::span<const Eigen::Vector3f> p, int leaf_size)
      : adaptor{std::vector<Eigen::Vector3f>(p.begin(), p.end())},
        tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(static_cast<std::size_t>(leaf_size))) {
    tree.buildIndex();
    order = store_in_leaf_order(tree, [&](const std::vector<std::uint32_t>& o) {
      for (std::size_t k = 0; k < o.size(); ++k) adaptor.points[k] = p[o[k]];
    });
  }
  PointAdaptor adaptor;
  PointTree tree;
  std::vector<std::uint32_t> order;  // slot -> caller's index
};

KdTree::KdTree(std::span<const Eigen::Vector3f> points, int leaf_size) {
  require(points.size() < (std::size_t{1} << 31), "KdTree: {} points are too many", points.size());
  require(leaf_size >= 1, "KdTree: leaf_size must be >= 1, got {}", leaf_size);
  impl_ = std::make_unique<Impl>(points, leaf_size);
}
KdTree::~KdTree() = default;
KdTree::KdTree(KdTree&&) noexcept = default;
KdTree& KdTree::operator=(KdTree&&) noexcept = default;

std::size_t KdTree::size() const { return impl_->adaptor.points.size(); }

std::span<const std::uint32_t> KdTree::order() const { return impl_->order; }

int KdTree::hybrid(const Eigen::Vector3f& q, float radius, int max_nn, std::vector<std::uint32_t>& idx,
                   std::vector<float>& dist2, bool sorted) const {
  idx.clear();
  dist2.clear();
  if (max_nn <= 0 || size() == 0) return 0;
  // Everything within the radius (inclusive, as FLANN's KNNRadiusResultSet
  // in Open3D: grid points sit exactly on it), then the max_nn nearest,
  // sorted by (distance, index). Cheaper than a bounded k-NN insertion sort
  // for the ~100 neighbours of FPFH.
  const float r2 = std::nextafter(radius * radius, std::numeric_limits<float>::max());
  if (max_nn <= kSmallK) {
    // Few neighbours wanted (normals, colour gradients): a bounded k-NN set.
    idx.resize(static_cast<std::size_t>(max_nn));
    dist2.resize(static_cast<std::size_t>(max_nn));
    RadiusKnnResultSet rs(static_cast<std::size_t>(max_nn), r2, idx.data(), dist2.data());
    impl_->tree.findNeighbors(rs, q.data(), nanoflann::SearchParams());
    idx.resize(rs.size());
    dist2.resize(rs.size());
    for (auto& i : idx) i = impl_->order[i];
    return static_cast<int>(rs.size());
  }
  thread_local std::vector<std::pair<std::uint32_t, float>> found;
  found.clear();
  nanoflann::RadiusResultSet<float, std::uint32_t> rs(r2, found);
  impl_->tree.findNeighbors(rs, q.data(), nanoflann::SearchParams(32, 0.0f, false));
  for (auto& f : found) f.first = impl_->order[f.first];
  const auto less = [](const auto& a, const auto& b) { return a.second < b.second || (a.second == b.second && a.first < b.first); };
  const std::size_t k = std::min(found.size(), static_cast<std::size_t>(max_nn));
  if (found.size() > k) std::nth_element(found.begin(), found.begin() + static_cast<std::ptrdiff_t>(k), found.end(), less);
  if (sorted)
    std::sort(found.begin(), found.begin() + static_cast<std::ptrdiff_t>(k), less);
  else if (k > 0)
    std::iter_swap(found.begin(), std::min_element(found.begin(), found.begin() + static_cast<std::ptrdiff_t>(k), less));
  idx.resize(k);
  dist2.resize(k);
  for (std::size_t i = 0; i < k; ++i) idx[i] = found[i].first, dist2[i] = found[i].second;
  return static_cast<int>(k);
}

int KdTree::nearest(const Eigen::Vector3f& q, float max_dist, float* dist2) const {
  if (size() == 0) return -1;
  std::uint32_t i = 0;
  float d = 0.0f;
  RadiusKnnResultSet rs(1, max_dist * max_dist, &i, &d);
  impl_->tree.findNeighbors(rs, q.data(), nanoflann::SearchParams());
  if (rs.size() == 0) return -1;
  if (dist2) *dist2 = d;
  return static_cast<int>(impl_->order[i]);
}

bool KdTree::any_within(const Eigen::Vector3f& q, float max_dist) const {
  if (size() == 0) return false;
  AnyWithinResultSet rs(max_dist * max_dist);
  impl_->tree.findNeighbors(rs, q.data(), nanoflann::SearchParams());
  return rs.found();
}

struct FeatureTree::Impl {
  explicit Impl(const Eigen::MatrixXf& m)
      : data(m), adaptor{&data}, tree(33, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(kFeatureLeafSize)) {
    tree.buildIndex();
    order = store_in_leaf_order(tree, [&](const std::vector<std::uint32_t>& o) {
      for (std::size_t k = 0; k < o.size(); ++k) data.col(static_cast<Eigen::Index>(k)) = m.col(o[k]);
    });
    slot_of.resize(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) slot_of[order[k]] = static_cast<std::uint32_t>(k);
  }
  Eigen::MatrixXf data;
  FeatureAdaptor adaptor;
  FeatTree tree;
  std::vector<std::uint32_t> order;    // slot -> column of the input
  std::vector<std::uint32_t> slot_of;  // column of the input -> slot
};

FeatureTree::FeatureTree(const Eigen::MatrixXf& features) {
  require(features.cols() > 0, "FeatureTree: no features");
  require(features.rows() == 33, "FeatureTree: features must have 33 rows (FPFH), got {}", features.rows());
  impl_ = std::make_unique<Impl>(features);
}
FeatureTree::~FeatureTree() = default;

std::span<const std::uint32_t> FeatureTree::order() const { return impl_->order; }

std::uint32_t FeatureTree::nearest(const float* q) const {
  NearestResultSet rs(std::numeric_limits<float>::infinity(), std::numeric_limits<std::uint32_t>::max(), impl_->order);
  impl_->tree.findNeighbors(rs, q, nanoflann::SearchParams());
  return rs.index();
}

std::uint32_t FeatureTree::nearest(const float* q, std::uint32_t hint) const {
  require(hint < impl_->order.size(), "FeatureTree::nearest: hint {} out of range", hint);
  // The hint's distance by the tree's own metric, so that ties resolve as unseeded.
  NearestResultSet rs(impl_->tree.distance.evalMetric(q, impl_->slot_of[hint], 33), hint, impl_->order);
  impl_->tree.findNeighbors(rs, q, nanoflann::SearchParams());
  return rs.index();
}

}  // namespace objscan::registration
