// estimate_motion: coarse-to-fine Gauss-Newton on eq. (1) of Choi et al. 2016.
//
// Per iteration at level l, with T = ref_from_cur:
//   E_icp  at level max(l, icp_finest_level)  (icp_term.h),
//   E_rgbd at level max(l, rgbd_finest_level) (rgbd_term.h),
//   H = H_icp / sigma_icp^2 + lambda H_rgbd / sigma_rgbd^2 + Lambda_prior,
//   g = g_icp / sigma_icp^2 + lambda g_rgbd / sigma_rgbd^2 + Lambda_prior e,
//   xi = -H^-1 g,  T <- exp(xi) T.
// Normalisation (the choice of lambda): sigma_icp is the RMS of the gated
// point-to-plane distances of this iteration, sigma_rgbd the t-distribution
// scale of Kerl eq. (12), both floored by a sensor-noise value. Each term is
// then a sum of squared unit-variance residuals (a negative log-likelihood),
// unitless, so one lambda (default 1: maximum likelihood for independent
// residuals) holds for every scan whatever its depth noise, contrast or size.
// The motion prior (Kerl 2013 sec. IV-C) is a Gaussian on e = log(T T0^-1),
// T0 the initial guess, with covariance diag(sigma_rot^2 I, sigma_t^2 I), in
// the same unitless scale; it only matters where the data do not constrain
// the motion. Under left perturbation e(xi) ~ e + xi to first order.
#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "objscan/core/error.h"
#include "objscan/odometry/icp_term.h"
#include "objscan/odometry/odometry.h"
#include "objscan/odometry/rgbd_term.h"

namespace objscan::odometry {

namespace {

struct Terms {
  bool icp = false, rgbd = false;
};

void check_inputs(const PreparedFrame& cur, const PreparedFrame& ref, const ModelMaps* model,
                  const OdometryOptions& o, Terms terms) {
  require(cur.levels() == o.num_levels && ref.levels() == o.num_levels,
          "estimate_motion: frames have {} and {} levels, the options {}", cur.levels(), ref.levels(),
          o.num_levels);
  for (int l = 0; l < o.num_levels; ++l) {
    if (terms.icp && l >= o.icp_finest_level) {
      require(cur.level(l).has_normals, "estimate_motion: current frame has no normals at level {}", l);
      require(model || ref.level(l).has_normals,
              "estimate_motion: reference frame has no normals at level {} (and no model)", l);
    }
    if (terms.rgbd && l >= o.rgbd_finest_level)
      require(cur.level(l).has_photometric && ref.level(l).has_photometric && ref.level(l).has_vertex,
              "estimate_motion: frames were not prepared for the photometric term at level {}", l);
  }
  if (model && terms.icp) {
    require(model->vertex_in_camera && model->normal_in_camera, "estimate_motion: ModelMaps has null maps");
    const auto& c = model->camera;
    for (const auto* m : {model->vertex_in_camera, model->normal_in_camera})
      require(m->width() == c.width && m->height() == c.height,
              "estimate_motion: model maps are {}x{}, the model camera {}x{}", m->width(), m->height(),
              c.width, c.height);
  }
}

TermStats term_stats(const NormalEquations& ne, double sigma, int valid) {
  TermStats s;
  s.correspondences = ne.associated;
  s.inliers = ne.inliers;
  // Of the pixels the term could use (a term cannot explain a pixel without
  // a normal, or without a gradient), else of the valid ones.
  const int base = ne.usable > 0 ? ne.usable : valid;
  s.inlier_ratio = base > 0 ? double(ne.inliers) / base : 0.0;
  s.rmse = ne.inliers > 0 ? std::sqrt(ne.sum_r2 / ne.inliers) : 0.0;
  s.sigma = sigma;
  s.valid = valid;
  s.usable = ne.usable;
  s.agreeing = ne.agreeing;
  return s;
}

// Smallest eigenvalue of S H S / mean eigenvalue, S = diag(1, 1, 1, d, d, d):
// translations measured in units of the mean depth d move pixels about as
// much as rotations in radians, so the value is unitless and scale-free.
double normalised_min_eigenvalue(const Matrix6d& H, double mean_depth) {
  Vector6d s;
  const double d = mean_depth > 0.0 ? mean_depth : 1.0;
  s << 1, 1, 1, d, d, d;
  const Matrix6d Hs = s.asDiagonal() * H * s.asDiagonal();
  const double mean = Hs.trace() / 6.0;
  if (!(mean > 0.0) || !std::isfinite(mean)) return 0.0;
  Eigen::SelfAdjointEigenSolver<Matrix6d> es(Hs / mean, Eigen::EigenvaluesOnly);
  return std::max(0.0, es.eigenvalues()(0));
}

}  // namespace

OdometryResult estimate_motion(const PreparedFrame& current, const PreparedFrame& reference,
                               const ModelMaps* model, const Pose& initial_ref_from_cur,
                               const OdometryOptions& options) {
  OdometryWorkspace workspace;
  return estimate_motion(current, reference, model, initial_ref_from_cur, options, workspace);
}

OdometryResult estimate_motion(const PreparedFrame& current, const PreparedFrame& reference,
                               const ModelMaps* model, const Pose& initial_ref_from_cur,
                               const OdometryOptions& o, OdometryWorkspace& ws) {
  o.check();
  const Terms terms{o.method != Method::kRgbd, o.method != Method::kIcp};
  check_inputs(current, reference, model, o, terms);
  const IcpGates gates{float(o.icp_max_distance_m),
                       float(std::cos(o.icp_max_normal_angle_deg * 3.14159265358979323846 / 180.0))};
  const RgbdSettings rs{float(o.rgbd_max_depth_diff_m), float(o.rgbd_min_gradient), float(o.t_dof),
                        o.t_scale_iterations, float(o.rgbd_min_sigma), float(o.rgbd_inlier_sigmas)};
  Vector6d prior = Vector6d::Zero();
  if (o.prior_rotation_sigma_rad > 0.0) {
    const double ir = 1.0 / (o.prior_rotation_sigma_rad * o.prior_rotation_sigma_rad);
    const double it = 1.0 / (o.prior_translation_sigma_m * o.prior_translation_sigma_m);
    prior << ir, ir, ir, it, it, it;
  }
  int finest = o.num_levels;
  if (terms.icp) finest = std::min(finest, o.icp_finest_level);
  if (terms.rgbd) finest = std::min(finest, o.rgbd_finest_level);

  OdometryResult res;
  Pose T = initial_ref_from_cur;
  const Pose T0_inv = initial_ref_from_cur.inverse();
  Matrix6d H_data = Matrix6d::Zero();
  double mean_depth = 0.0;
  for (int l = o.num_levels - 1; l >= finest; --l) {
    const int li = std::max(l, o.icp_finest_level), lr = std::max(l, o.rgbd_finest_level);
    const PyramidLevel& ci = current.level(li);
    IcpModel im;
    if (model) im = {model->vertex_in_camera, model->normal_in_camera, model->camera, model->model_from_ref};
    else im = {&reference.level(li).vertex, &reference.level(li).normal, reference.camera(li)};
    // The finest level a term uses may be thinned to a checkerboard (speed).
    IcpGates g_l = gates;
    g_l.checkerboard = o.finest_checkerboard && li == o.icp_finest_level;
    RgbdSettings rs_l = rs;
    rs_l.checkerboard = o.finest_checkerboard && lr == o.rgbd_finest_level;
    float rgbd_sigma = 0.0f;  // Kerl's scale, carried from step to step within a level
    bool converged = false, too_few = false;
    for (int it = 0; it < o.iterations[static_cast<std::size_t>(l)]; ++it) {
      NormalEquations icp;
      RgbdTerm rgbd;
      if (terms.icp) icp = accumulate_icp(ci, im, T, g_l);
      if (terms.rgbd) {
        // Kerl's scale: to its fixed point at the level's start, then one step per iteration.
        if (it == 0) rgbd_sigma = rgbd_scale(current.level(lr), reference.level(lr), T, rs_l, ws.rgbd_residuals);
        if (rgbd_sigma > 0.0f) {
          rgbd = accumulate_rgbd(current.level(lr), reference.level(lr), T, rs_l, rgbd_sigma);
          rgbd_sigma = rgbd.next_sigma;
        }
      }
      const bool use_icp = icp.count >= o.min_correspondences;
      const bool use_rgbd = rgbd.equations.count >= o.min_correspondences;
      too_few = !use_icp && !use_rgbd;
      if (too_few) break;
      const double s2_icp = std::max(o.icp_min_sigma_m * o.icp_min_sigma_m,
                                     icp.count > 0 ? icp.sum_wr2 / icp.count : 0.0);
      const double w_icp = use_icp ? 1.0 / s2_icp : 0.0;
      const double w_rgbd = use_rgbd ? o.lambda_rgbd / (double(rgbd.sigma) * rgbd.sigma) : 0.0;
      H_data = w_icp * icp.hessian() + w_rgbd * rgbd.equations.hessian();
      const Vector6d g = w_icp * icp.gradient() + w_rgbd * rgbd.equations.gradient();
      res.icp = term_stats(icp, std::sqrt(s2_icp), ci.valid_pixels / (g_l.checkerboard ? 2 : 1));
      res.rgbd = term_stats(rgbd.equations, rgbd.sigma,
                           reference.level(lr).valid_pixels / (rs_l.checkerboard ? 2 : 1));
      res.rgbd.correspondences = rgbd.equations.count;
      mean_depth = use_icp ? ci.mean_depth : current.level(lr).mean_depth;
      // Gauss-Newton step with the motion prior: (H + L) xi = -(g + L e).
      const Vector6d e = se3_log(T * T0_inv);
      const Matrix6d A = H_data + Matrix6d(prior.asDiagonal());
      const Vector6d b = -(g + prior.cwiseProduct(e));
      const Eigen::LDLT<Matrix6d> ldlt(A);
      const Vector6d xi = ldlt.solve(b);
      if (ldlt.info() != Eigen::Success || !xi.allFinite() || !(ldlt.vectorD().minCoeff() > 0.0)) {
        res.stop = StopReason::kNumericalFailure;
        res.ref_from_cur = T;
        res.information = H_data;
        res.degenerate = true;
        return res;
      }
      T = se3_exp(xi) * T;
      // Keep the rotation on SO(3): products of updates drift off it by
      // rounding, and callers invert the result (a transpose).
      T.linear() = project_to_so3(T.linear());
      ++res.iterations;
      // A level's tolerance grows with its pixel size (2^l): coarse levels only
      // need to bring the estimate into the next level's basin.
      if (xi.head<3>().norm() + xi.tail<3>().norm() < o.convergence_eps * double(1 << l)) {
        converged = true;
        break;
      }
    }
    if (l == finest)
      res.stop = too_few ? StopReason::kTooFewCorrespondences
                         : (converged ? StopReason::kConverged : StopReason::kMaxIterations);
  }
  res.ref_from_cur = T;
  res.information = H_data;
  res.min_eigenvalue = normalised_min_eigenvalue(H_data, mean_depth);
  res.degenerate = res.min_eigenvalue < o.degenerate_eigenvalue;
  return res;
}

}  // namespace objscan::odometry
