// Photometric term at one level (rgbd_term.h).
#include "objscan/odometry/rgbd_term.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "objscan/core/parallel.h"
#include "objscan/odometry/residuals.h"

namespace objscan::odometry {

namespace {

// Kerl eq. (12) summand.
inline double scale_summand(double r2, double sigma2, double nu) { return r2 * (nu + 1.0) / (nu + r2 / sigma2); }

// The warp of one level pair at one pose.
struct Warp {
  Eigen::Matrix3f R_cr;
  Eigen::Vector3f t_cr;
  PinholeF cam;
  BilinearTexelSampler<IntensityTexel> sampler;
  const PyramidLevel* reference;
  float max_depth_diff, min_g2;
  bool checkerboard;

  Warp(const PyramidLevel& current, const PyramidLevel& ref, const Pose& ref_from_cur, const RgbdSettings& s)
      : sampler{current.texels.data(), current.texels.width(), current.texels.height(), current.texels.stride()},
        reference(&ref),
        max_depth_diff(s.max_depth_diff_m),
        min_g2(s.min_gradient * s.min_gradient),
        checkerboard(s.checkerboard) {
    const Pose cur_from_ref = ref_from_cur.inverse();
    R_cr = cur_from_ref.linear().cast<float>();
    t_cr = cur_from_ref.translation().cast<float>();
    const PinholeCamera& c = current.camera;
    cam = {float(c.fx), float(c.fy), float(c.cx), float(c.cy)};
  }

  // Calls fn(x, r, J) for every reference pixel of row y that warps validly
  // (with_jacobian: J is filled); returns the pixels with depth and gradient.
  template <bool with_jacobian, typename Fn>
  int row(int y, Fn&& fn) const {
    int usable = 0;
    const Eigen::Vector3f* pv = reference->vertex.row(y);
    const IntensityTexel* tx = reference->texels.row(y);
    const int step = checkerboard ? 2 : 1;
    for (int x = checkerboard ? (y & 1) : 0; x < reference->vertex.width(); x += step) {
      if (pv[x].z() <= 0.0f) continue;
      if (tx[x].grad_u * tx[x].grad_u + tx[x].grad_v * tx[x].grad_v < min_g2) continue;
      ++usable;
      PhotometricSample<float> ps;
      if (!photometric_sample<float>(pv[x], tx[x].intensity, R_cr, t_cr, cam, sampler, ps)) continue;
      if (std::abs(ps.depth_cur - ps.p_cur.z()) > max_depth_diff) continue;
      if constexpr (with_jacobian) fn(x, ps.residual, photometric_jacobian<float>(pv[x], R_cr, cam, ps));
      else fn(x, ps.residual, Vector6f());
    }
    return usable;
  }
};

struct ScaleAcc {
  double sum = 0.0;
  int count = 0;
  void operator+=(const ScaleAcc& o) {
    sum += o.sum;
    count += o.count;
  }
};

}  // namespace

double t_scale_step(const float* residuals, int n, double sigma2, double nu) {
  double sum = 0.0;
  int count = 0;
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(residuals[i])) continue;
    sum += scale_summand(double(residuals[i]) * residuals[i], sigma2, nu);
    ++count;
  }
  return count > 0 ? sum / count : sigma2;
}

float rgbd_scale(const PyramidLevel& current, const PyramidLevel& reference, const Pose& ref_from_cur,
                 const RgbdSettings& s, std::vector<float>& residuals) {
  const int w = reference.vertex.width(), h = reference.vertex.height();
  residuals.assign(static_cast<std::size_t>(w) * h, std::numeric_limits<float>::quiet_NaN());
  const Warp warp(current, reference, ref_from_cur, s);
  const ScaleAcc rms = parallel_reduce<ScaleAcc>(
      0, h,
      [&](std::ptrdiff_t y, ScaleAcc& acc) {
        float* out = residuals.data() + y * w;
        warp.row<false>(static_cast<int>(y), [&](int x, float r, const Vector6f&) {
          out[x] = r;
          acc.sum += double(r) * r;
          ++acc.count;
        });
      },
      4);
  if (rms.count == 0) return 0.0f;
  const double floor2 = double(s.min_sigma) * s.min_sigma;
  double sigma2 = std::max(rms.sum / rms.count, floor2);
  for (int it = 0; it < s.scale_iterations; ++it) {
    const ScaleAcc a = parallel_reduce<ScaleAcc>(
        0, h,
        [&](std::ptrdiff_t y, ScaleAcc& acc) {
          const float* r = residuals.data() + y * w;
          for (int x = 0; x < w; ++x)
            if (r[x] == r[x]) {
              acc.sum += scale_summand(double(r[x]) * r[x], sigma2, s.nu);
              ++acc.count;
            }
        },
        8);
    const double next = std::max(a.sum / a.count, floor2);
    const bool done = std::abs(next / sigma2 - 1.0) < 1e-3;
    sigma2 = next;
    if (done) break;
  }
  return static_cast<float>(std::sqrt(sigma2));
}

RgbdTerm accumulate_rgbd(const PyramidLevel& current, const PyramidLevel& reference,
                         const Pose& ref_from_cur, const RgbdSettings& s, float sigma) {
  const Warp warp(current, reference, ref_from_cur, s);
  const double sigma2 = double(sigma) * sigma;
  const float inv_s2 = static_cast<float>(1.0 / sigma2);
  const float inlier_r = s.inlier_sigmas * sigma;
  struct Acc {
    NormalEquations ne;
    double scale_sum = 0.0;
    void operator+=(const Acc& o) {
      ne += o.ne;
      scale_sum += o.scale_sum;
    }
  };
  const Acc acc = parallel_reduce<Acc>(
      0, reference.vertex.height(),
      [&](std::ptrdiff_t y, Acc& a) {
        RowAccumulator row;
        a.ne.usable += warp.row<true>(static_cast<int>(y), [&](int, float r, const Vector6f& J) {
          row.add(J, r, t_weight(r, inv_s2, s.nu));
          a.scale_sum += scale_summand(double(r) * r, sigma2, s.nu);
          if (std::abs(r) <= inlier_r) {
            a.ne.sum_r2 += double(r) * r;
            ++a.ne.inliers;
          }
        });
        row.flush(a.ne);
      },
      4);
  RgbdTerm term;
  term.equations = acc.ne;
  term.equations.associated = acc.ne.count;
  term.sigma = sigma;
  const double floor2 = double(s.min_sigma) * s.min_sigma;
  term.next_sigma = acc.ne.count > 0
                        ? static_cast<float>(std::sqrt(std::max(acc.scale_sum / acc.ne.count, floor2)))
                        : sigma;
  return term;
}

}  // namespace objscan::odometry
