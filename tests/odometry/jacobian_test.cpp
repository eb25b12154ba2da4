// Analytic Jacobians of the per-pixel residuals (residuals.h) against
// central differences of the residual under the left perturbation
// T <- exp(xi) T of T = ref_from_cur (core/se3.h), in double.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "objscan/core/se3.h"
#include "objscan/odometry/pyramid.h"
#include "objscan/odometry/residuals.h"
#include "testing/testing.h"

namespace objscan::odometry {
namespace {

using V3 = Eigen::Vector3d;
using V6 = Vec6<double>;

// Central differences of f(xi) along each twist axis.
template <typename F>
V6 numeric_jacobian(F f, double h = 1e-6) {
  V6 J;
  for (int k = 0; k < 6; ++k) {
    Vector6d e = Vector6d::Zero();
    e[k] = h;
    J[k] = (f(e) - f(-e)) / (2.0 * h);
  }
  return J;
}

TEST(IcpJacobian, MatchesNumericDifferences) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Pose T = testing::random_pose(rng, 0.5, 0.3);
    const V3 p_cur(U(rng), U(rng), 1.5 + U(rng));
    const V3 q = T * p_cur + V3(U(rng), U(rng), U(rng)) * 0.05;
    const V3 n = V3(U(rng), U(rng), U(rng)).normalized();
    auto r = [&](const Vector6d& xi) { return icp_residual<double>(se3_exp(xi) * T * p_cur, q, n); };
    const V6 analytic = icp_jacobian<double>(T * p_cur, n);
    const V6 numeric = numeric_jacobian(r);
    EXPECT_LE((analytic - numeric).norm(), 1e-7 * (1.0 + analytic.norm())) << "trial " << trial;
  }
}

// The model raycast from another camera: r = n_m . (M exp(xi) T p - q_m).
TEST(IcpJacobian, ModelSeenFromAnotherCameraMatchesNumericDifferences) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Pose T = testing::random_pose(rng, 0.5, 0.3);
    const Pose model_from_ref = testing::random_pose(rng, 0.8, 0.5);
    const V3 p_cur(U(rng), U(rng), 1.5 + U(rng));
    const V3 q_m = model_from_ref * T * p_cur + V3(U(rng), U(rng), U(rng)) * 0.05;
    const V3 n_m = V3(U(rng), U(rng), U(rng)).normalized();
    auto r = [&](const Vector6d& xi) { return icp_residual<double>(model_from_ref * (se3_exp(xi) * T * p_cur), q_m, n_m); };
    const V6 analytic = icp_jacobian_in_model<double>(T * p_cur, n_m, model_from_ref.linear());
    const V6 numeric = numeric_jacobian(r);
    EXPECT_LE((analytic - numeric).norm(), 1e-7 * (1.0 + analytic.norm())) << "trial " << trial;
  }
}

// A smooth analytic image with its exact gradient; depth = that of the
// warped point (so the sampler never rejects).
struct AnalyticSampler {
  bool sample(double u, double v, double& i, double& du, double& dv, double& depth) const {
    i = 0.5 + 0.2 * std::sin(0.07 * u + 0.3) * std::cos(0.05 * v) + 0.001 * u;
    du = 0.2 * 0.07 * std::cos(0.07 * u + 0.3) * std::cos(0.05 * v) + 0.001;
    dv = -0.2 * 0.05 * std::sin(0.07 * u + 0.3) * std::sin(0.05 * v);
    depth = 1.0;
    return true;
  }
};

// The residual of reference point p_ref under exp(xi) T, T = ref_from_cur.
template <typename Sampler>
double photometric_r(const Vector6d& xi, const Pose& T, const V3& p_ref, double i_ref,
                     const Pinhole<double>& cam, const Sampler& s) {
  const Pose cur_from_ref = (se3_exp(xi) * T).inverse();
  PhotometricSample<double> ps;
  const Eigen::Matrix3d R = cur_from_ref.linear();
  const V3 t = cur_from_ref.translation();
  EXPECT_TRUE(photometric_sample<double>(p_ref, i_ref, R, t, cam, s, ps));
  return ps.residual;
}

TEST(PhotometricJacobian, WarpProjectionAndGradientChainMatchNumericDifferences) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const Pinhole<double> cam{525.0, 520.0, 319.5, 239.5};
  const AnalyticSampler sampler;
  for (int trial = 0; trial < 50; ++trial) {
    const Pose T = testing::random_pose(rng, 0.1, 0.1);
    const V3 p_ref(0.4 * U(rng), 0.3 * U(rng), 1.2 + 0.5 * U(rng));
    const double i_ref = 0.4;
    const Pose cur_from_ref = T.inverse();
    PhotometricSample<double> ps;
    const Eigen::Matrix3d R = cur_from_ref.linear();
    ASSERT_TRUE(photometric_sample<double>(p_ref, i_ref, R, cur_from_ref.translation(), cam, sampler, ps));
    const V6 analytic = photometric_jacobian<double>(p_ref, R, cam, ps);
    const V6 numeric =
        numeric_jacobian([&](const Vector6d& xi) { return photometric_r(xi, T, p_ref, i_ref, cam, sampler); });
    EXPECT_LE((analytic - numeric).norm(), 1e-6 * (1e-3 + analytic.norm())) << "trial " << trial;
  }
}

// The packed texels' central-difference gradient, bilinearly sampled, against
// differences of the bilinearly sampled intensity of a smooth image: the
// image-gradient part of the chain as the solver evaluates it (float).
TEST(PhotometricJacobian, TexelGradientsMatchIntensityDifferences) {
  const int w = 120, h = 90;
  ImageF intensity(w, h), depth(w, h, 1.0f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      intensity(x, y) = 0.5f + 0.2f * std::sin(0.11f * x) * std::cos(0.07f * y + 0.2f);
  Image<IntensityTexel> texels;
  make_texels(intensity, depth, texels);
  const BilinearTexelSampler<IntensityTexel> s{texels.data(), w, h, texels.stride()};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<float> Uu(5.0f, w - 6.0f), Uv(5.0f, h - 6.0f);
  for (int trial = 0; trial < 200; ++trial) {
    const float u = Uu(rng), v = Uv(rng);
    float i = 0, du = 0, dv = 0, d = 0, ip = 0, im = 0, g1 = 0, g2 = 0, dd = 0;
    ASSERT_TRUE(s.sample(u, v, i, du, dv, d));
    // One-pixel central differences of the sampled intensity.
    ASSERT_TRUE(s.sample(u + 1.0f, v, ip, g1, g2, dd));
    s.sample(u - 1.0f, v, im, g1, g2, dd);
    EXPECT_NEAR(du, 0.5f * (ip - im), 2e-3f);
    s.sample(u, v + 1.0f, ip, g1, g2, dd);
    s.sample(u, v - 1.0f, im, g1, g2, dd);
    EXPECT_NEAR(dv, 0.5f * (ip - im), 2e-3f);
  }
}

TEST(PhotometricJacobian, FloatSolverPathMatchesDouble) {
  // The float instantiation the solver uses agrees with the double one.
  const Pinhole<double> camd{525.0, 525.0, 319.5, 239.5};
  const PinholeF camf{525.0f, 525.0f, 319.5f, 239.5f};
  std::mt19937_64 rng(5);
  const Pose T = testing::random_pose(rng, 0.05, 0.05);
  const Pose cur_from_ref = T.inverse();
  const V3 p_ref(0.1, -0.2, 1.3);
  struct FloatSampler {
    bool sample(float u, float v, float& i, float& du, float& dv, float& depth) const {
      double id, dud, dvd, dd;
      AnalyticSampler{}.sample(u, v, id, dud, dvd, dd);
      i = float(id), du = float(dud), dv = float(dvd), depth = float(dd);
      return true;
    }
  };
  PhotometricSample<double> psd;
  PhotometricSample<float> psf;
  const Eigen::Matrix3d Rd = cur_from_ref.linear();
  const Eigen::Matrix3f Rf = Rd.cast<float>();
  ASSERT_TRUE(photometric_sample<double>(p_ref, 0.4, Rd, cur_from_ref.translation(), camd, AnalyticSampler{}, psd));
  ASSERT_TRUE(photometric_sample<float>(p_ref.cast<float>(), 0.4f, Rf, cur_from_ref.translation().cast<float>(),
                                        camf, FloatSampler{}, psf));
  const V6 Jd = photometric_jacobian<double>(p_ref, Rd, camd, psd);
  const Vector6f Jf = photometric_jacobian<float>(p_ref.cast<float>(), Rf, camf, psf);
  EXPECT_LE((Jd - Jf.cast<double>()).norm(), 1e-4 * Jd.norm());
  EXPECT_NEAR(psd.residual, psf.residual, 1e-5);
}

}  // namespace
}  // namespace objscan::odometry
