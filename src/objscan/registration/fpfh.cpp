#include "objscan/registration/fpfh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "objscan/core/error.h"
#include "objscan/core/parallel.h"
#include "objscan/registration/fpfh_math.h"
#include "objscan/registration/kdtree.h"

namespace objscan::registration {

namespace {

// The cloud in the k-d tree's leaf order (slot s holds the caller's point
// order[s]): a point's neighbours then lie close in memory, which makes the
// gathers of both passes cache hits on unordered input.
struct SlotCloud {
  std::vector<Eigen::Vector3f> p, n;
  std::vector<std::uint32_t> order;    // slot -> caller's index
  std::vector<std::uint32_t> slot_of;  // caller's index -> slot
};

SlotCloud slot_cloud(const PointCloud& cloud, const KdTree& tree) {
  SlotCloud c;
  c.order.assign(tree.order().begin(), tree.order().end());
  c.slot_of.resize(c.order.size());
  c.p.resize(c.order.size());
  c.n.resize(c.order.size());
  for (std::size_t s = 0; s < c.order.size(); ++s) {
    c.slot_of[c.order[s]] = static_cast<std::uint32_t>(s);
    c.p[s] = cloud.points[c.order[s]];
    c.n[s] = cloud.normals[c.order[s]];
  }
  return c;
}

// Neighbour lists of every slot (CSR, slot indices): searched once, used by both passes.
struct Neighbours {
  std::vector<std::uint32_t> offset;  // n + 1
  std::vector<std::uint32_t> idx;
  std::vector<float> dist2;
};

// Chunks of slots searched in parallel, each into its own lists, then
// concatenated in slot order (no n x max_nn scratch).
Neighbours find_neighbours(const KdTree& tree, const SlotCloud& c, const FpfhOptions& o) {
  constexpr std::size_t kChunk = 256;
  const std::size_t n = c.p.size(), chunks = (n + kChunk - 1) / kChunk;
  std::vector<std::vector<std::uint32_t>> cidx(chunks);
  std::vector<std::vector<float>> cd2(chunks);
  Neighbours nb;
  nb.offset.assign(n + 1, 0);
  parallel_for(0, static_cast<std::ptrdiff_t>(chunks), [&](std::ptrdiff_t ch) {
    std::vector<std::uint32_t> idx;
    std::vector<float> d2;
    auto& out_i = cidx[static_cast<std::size_t>(ch)];
    auto& out_d = cd2[static_cast<std::size_t>(ch)];
    const std::size_t e = std::min(n, (static_cast<std::size_t>(ch) + 1) * kChunk);
    for (std::size_t s = static_cast<std::size_t>(ch) * kChunk; s < e; ++s) {
      // Order is irrelevant to the sums; neighbour 0 must be the nearest (the point itself).
      const int k = tree.hybrid(c.p[s], static_cast<float>(o.radius), o.max_nn, idx, d2, false);
      for (auto j : idx) out_i.push_back(c.slot_of[j]);
      out_d.insert(out_d.end(), d2.begin(), d2.end());
      nb.offset[s + 1] = static_cast<std::uint32_t>(k);
    }
  });
  for (std::size_t s = 0; s < n; ++s) nb.offset[s + 1] += nb.offset[s];
  nb.idx.resize(nb.offset[n]);
  nb.dist2.resize(nb.offset[n]);
  parallel_for(0, static_cast<std::ptrdiff_t>(chunks), [&](std::ptrdiff_t ch) {
    const std::uint32_t at = nb.offset[static_cast<std::size_t>(ch) * kChunk];
    std::copy(cidx[static_cast<std::size_t>(ch)].begin(), cidx[static_cast<std::size_t>(ch)].end(), nb.idx.begin() + at);
    std::copy(cd2[static_cast<std::size_t>(ch)].begin(), cd2[static_cast<std::size_t>(ch)].end(), nb.dist2.begin() + at);
  });
  return nb;
}

// Open3D ComputeSPFHFeature: neighbour 0 is the point itself and is skipped;
// each pair adds 100 / (k - 1) to its three bins (counted, then scaled).
Eigen::MatrixXd compute_spfh(const SlotCloud& c, const Neighbours& nb) {
  const auto n = static_cast<Eigen::Index>(c.p.size());
  Eigen::MatrixXd spfh = Eigen::MatrixXd::Zero(kFpfhDims, n);
  parallel_for(0, n, [&](std::ptrdiff_t i) {
    const auto s = static_cast<std::size_t>(i);
    const std::uint32_t b = nb.offset[s], e = nb.offset[s + 1];
    if (e - b <= 1) return;
    std::array<int, kFpfhDims> count{};
    for (std::uint32_t k = b + 1; k < e; ++k) {
      const std::uint32_t j = nb.idx[k];
      const Eigen::Vector3i bin = pair_bins_fast(c.p[s], c.n[s], c.p[j], c.n[j]);
      ++count[static_cast<std::size_t>(bin[0])];
      ++count[static_cast<std::size_t>(kFpfhBinsPerFeature + bin[1])];
      ++count[static_cast<std::size_t>(2 * kFpfhBinsPerFeature + bin[2])];
    }
    const double incr = 100.0 / static_cast<double>(e - b - 1);
    for (int d = 0; d < kFpfhDims; ++d) spfh(d, i) = count[static_cast<std::size_t>(d)] * incr;
  }, 64);
  return spfh;
}

}  // namespace

void FpfhOptions::check() const {
  require(radius > 0.0 && std::isfinite(radius), "FpfhOptions.radius must be > 0, got {}", radius);
  require(max_nn >= 2, "FpfhOptions.max_nn must be >= 2, got {}", max_nn);
}

Eigen::MatrixXf compute_fpfh(const PointCloud& cloud, const FpfhOptions& options) {
  options.check();
  cloud.check();
  require(cloud.has_normals(), "compute_fpfh: the cloud has no normals");
  const auto n = static_cast<Eigen::Index>(cloud.points.size());
  Eigen::MatrixXf out = Eigen::MatrixXf::Zero(kFpfhDims, n);
  if (n == 0) return out;
  const KdTree tree(cloud.points);
  const SlotCloud c = slot_cloud(cloud, tree);
  const Neighbours nb = find_neighbours(tree, c, options);
  const Eigen::MatrixXd spfh = compute_spfh(c, nb);
  // Open3D ComputeFPFHFeature: weighted neighbour sum, blocks normalised to 100, plus own SPFH.
  parallel_for(0, n, [&](std::ptrdiff_t i) {
    const auto s = static_cast<std::size_t>(i);
    const std::uint32_t b = nb.offset[s], e = nb.offset[s + 1];
    if (e - b <= 1) return;
    Eigen::Matrix<double, kFpfhDims, 1> acc = Eigen::Matrix<double, kFpfhDims, 1>::Zero();
    for (std::uint32_t k = b + 1; k < e; ++k) {
      const double d2 = nb.dist2[k];
      if (d2 == 0.0) continue;
      acc += spfh.col(nb.idx[k]) * (1.0 / d2);
    }
    for (int blk = 0; blk < 3; ++blk) {
      auto seg = acc.segment<kFpfhBinsPerFeature>(blk * kFpfhBinsPerFeature);
      const double sum = seg.sum();
      if (sum != 0.0) seg *= 100.0 / sum;
    }
    out.col(c.order[s]) = (acc + spfh.col(i)).cast<float>();
  }, 64);
  return out;
}

}  // namespace objscan::registration
