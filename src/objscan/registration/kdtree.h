// k-d trees over 3-D points and 33-D features (nanoflann behind a pimpl, so
// callers need not include it). Queries are const and thread-safe.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace objscan::registration {

// A tree over 3-D points (copied at construction, stored in leaf order).
class KdTree {
 public:
  // leaf_size: nanoflann's leaf_max_size, >= 1 (small favours nearest()
  // and any_within(), ~16 the radius searches of FPFH and normals).
  explicit KdTree(std::span<const Eigen::Vector3f> points, int leaf_size = 16);
  ~KdTree();
  KdTree(KdTree&&) noexcept;
  KdTree& operator=(KdTree&&) noexcept;

  // Open3D's hybrid search: the (at most) max_nn nearest points within
  // radius, written to idx / dist2 (resized). Returns the count. Sorted by
  // (distance, index) if `sorted`, else only the nearest is first.
  int hybrid(const Eigen::Vector3f& q, float radius, int max_nn, std::vector<std::uint32_t>& idx,
             std::vector<float>& dist2, bool sorted = true) const;
  // The nearest point strictly closer than max_dist, or -1; *dist2 its squared distance.
  int nearest(const Eigen::Vector3f& q, float max_dist, float* dist2) const;
  // Whether some point lies strictly closer than max_dist (stops at the first found).
  bool any_within(const Eigen::Vector3f& q, float max_dist) const;
  std::size_t size() const;
  // The caller's point indices in the tree's leaf order (a spatially coherent
  // permutation): queries issued in this order hit the cache.
  std::span<const std::uint32_t> order() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A tree over 33 x n FPFH feature columns.
class FeatureTree {
 public:
  explicit FeatureTree(const Eigen::MatrixXf& features);
  ~FeatureTree();
  // The column nearest to q (33 floats); of equally near ones the lowest.
  std::uint32_t nearest(const float* q) const;
  // The same answer, seeded with a candidate column: found sooner when the
  // candidate is the answer or close to it.
  std::uint32_t nearest(const float* q, std::uint32_t hint) const;
  // The columns in the tree's leaf order (similar features adjacent).
  std::span<const std::uint32_t> order() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace objscan::registration
