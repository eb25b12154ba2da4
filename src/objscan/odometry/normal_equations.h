// The 6x6 Gauss-Newton normal equations H = sum w J^T J, g = sum w J r,
// accumulated in double (upper triangle only), as the Acc of the
// deterministic core/parallel.h parallel_reduce.
#pragma once

#include <array>

#include "objscan/core/se3.h"
#include "objscan/odometry/residuals.h"

namespace objscan::odometry {

struct NormalEquations {
  std::array<double, 21> h{};  // upper triangle of H, row by row
  std::array<double, 6> g{};   // J^T W r
  double sum_wr2 = 0.0;        // sum w r^2
  double sum_r2 = 0.0;         // sum r^2 over inliers (for the RMSE)
  int count = 0;               // residuals accumulated
  int inliers = 0;             // of those, inliers (term-specific)
  int associated = 0;          // candidate pairs before the gates (ICP)
  int usable = 0;              // pixels the term could use (ICP: depth and a normal; RGBD: depth and gradient)
  int agreeing = 0;            // ICP: associated pairs within the sensor's noise (icp_agrees)

  void add(const Vector6f& J, float r, float w) {
    const double wd = w;
    int k = 0;
    for (int i = 0; i < 6; ++i) {
      const double wji = wd * J[i];
      for (int j = i; j < 6; ++j) h[k++] += wji * J[j];
      g[i] += wji * r;
    }
    sum_wr2 += wd * r * r;
    ++count;
  }

  void operator+=(const NormalEquations& o) {
    for (int k = 0; k < 21; ++k) h[k] += o.h[k];
    for (int k = 0; k < 6; ++k) g[k] += o.g[k];
    sum_wr2 += o.sum_wr2;
    sum_r2 += o.sum_r2;
    count += o.count;
    inliers += o.inliers;
    associated += o.associated;
    usable += o.usable;
    agreeing += o.agreeing;
  }

  Matrix6d hessian() const {
    Matrix6d H;
    int k = 0;
    for (int i = 0; i < 6; ++i)
      for (int j = i; j < 6; ++j) H(i, j) = H(j, i) = h[k++];
    return H;
  }
  Vector6d gradient() const { return Vector6d(g.data()); }
};

// The terms of one image row, summed in float (at most a few hundred terms,
// relative rounding ~1e-5, far below what Gauss-Newton needs), then added to
// the double NormalEquations once per row: the per-pixel work stays in float.
// H is kept as full 6x8 rows (J padded with zeros) so that every loop has a
// fixed trip count and vectorises; each stored element sums the same products
// (w J_i) J_j in the same order as a triangular loop would.
struct RowAccumulator {
  static constexpr int kPad = 8;
  alignas(32) float h[6][kPad] = {};
  alignas(32) float g[kPad] = {};
  float sum_wr2 = 0.0f;
  int count = 0;

  void add(const Vector6f& J, float r, float w) {
    alignas(32) float j[kPad] = {J[0], J[1], J[2], J[3], J[4], J[5], 0.0f, 0.0f};
    alignas(32) float wj[kPad];
    for (int k = 0; k < kPad; ++k) wj[k] = w * j[k];
    for (int i = 0; i < 6; ++i)
      for (int k = 0; k < kPad; ++k) h[i][k] += wj[i] * j[k];
    for (int k = 0; k < kPad; ++k) g[k] += wj[k] * r;
    sum_wr2 += w * r * r;
    ++count;
  }

  void flush(NormalEquations& ne) const {
    std::size_t k = 0;
    for (int i = 0; i < 6; ++i)
      for (int j = i; j < 6; ++j) ne.h[k++] += h[i][j];
    for (int i = 0; i < 6; ++i) ne.g[static_cast<std::size_t>(i)] += g[i];
    ne.sum_wr2 += sum_wr2;
    ne.count += count;
  }
};

}  // namespace objscan::odometry
