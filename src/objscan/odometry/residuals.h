// Per-pixel maths of the two terms of eq. (1) (Choi et al. 2016), as small
// inline functions of plain values so that another backend (CUDA) can reuse
// them. Float arithmetic; the caller accumulates in double.
//
// The unknown is T = ref_from_cur, perturbed on the left, T <- exp(xi) T,
// xi = [omega; v] (core/se3.h). Jacobians are d r / d xi at xi = 0.
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace objscan::odometry {

using Vector6f = Eigen::Matrix<float, 6, 1>;
template <typename S>
using Vec3 = Eigen::Matrix<S, 3, 1>;
template <typename S>
using Vec6 = Eigen::Matrix<S, 6, 1>;

// Scalar S is float in the solver; the tests instantiate double.

// ---- E_icp, eq. (2) of Choi 2016: point-to-plane ---------------------------
// p_in_ref = T * p_cur (the current frame's point in the reference camera), q
// and n the model's vertex and unit normal it was associated with:
//   r = n . (T p - q)
template <typename S>
inline S icp_residual(const Vec3<S>& p_in_ref, const Vec3<S>& q, const Vec3<S>& n) {
  return n.dot(p_in_ref - q);
}
// Axial depth noise of a structured-light sensor (Kinect v1, PrimeSense),
// Nguyen, Izadi, Lovell 3DIMPVT 2012, eq. (5) at normal incidence:
// sigma_z = 0.0012 + 0.0019 (z - 0.4)^2 metres.
template <typename S>
inline S axial_noise_sigma(S z_m) {
  const S d = z_m - S(0.4);
  return S(0.0012) + S(0.0019) * d * d;
}
// Whether a point-to-plane residual r at depth z is within what the sensor's
// noise explains: |r| <= max(1 cm, 3 sigma_z). The share of such pairs among
// the associated ones is validation's agreement (tracking/validation.h).
template <typename S>
inline bool icp_agrees(S r, S z_m) {
  const S tol = std::max(S(0.01), S(3) * axial_noise_sigma(z_m));
  return std::abs(r) <= tol;
}
// d/dxi of n . (exp(xi) T p - q): exp(xi) y ~ y + omega x y + v, so
// d r / d omega = (T p) x n, d r / d v = n.
template <typename S>
inline Vec6<S> icp_jacobian(const Vec3<S>& p_in_ref, const Vec3<S>& n) {
  const Vec3<S> c = p_in_ref.cross(n);
  Vec6<S> J;
  J(0) = c.x(), J(1) = c.y(), J(2) = c.z(), J(3) = n.x(), J(4) = n.y(), J(5) = n.z();
  return J;
}

// The model raycast from another camera (model_from_ref = (R_m, t_m), e.g.
// at the pose a gap's motion predicts): r = n_m . (R_m T p + t_m - q_m) with
// q_m, n_m in the model camera; d r / d xi = icp_jacobian(T p, R_m^T n_m).
template <typename S>
inline Vec6<S> icp_jacobian_in_model(const Vec3<S>& p_in_ref, const Vec3<S>& n_in_model,
                                     const Eigen::Matrix<S, 3, 3>& R_model_from_ref) {
  return icp_jacobian<S>(p_in_ref, Vec3<S>(R_model_from_ref.transpose() * n_in_model));
}

// ---- E_rgbd, eq. (3) of Choi 2016 / Kerl 2013 eq. (3)-(5): photometric ------
// The reference pixel's point p_ref (its depth back-projected) is warped into
// the current camera, p_cur = T^-1 p_ref = R_cr p_ref + t_cr, projected by the
// pinhole (fx, fy, cx, cy), and the current intensity is sampled there:
//   r = I_cur(pi(T^-1 p_ref)) - I_ref(x).
// A Sampler has  bool sample(S u, S v, S& i, S& di_du, S& di_dv, S& depth)
// const  (false outside the image or where it cannot interpolate); depth is
// the current frame's depth there (0 = none).
template <typename S>
struct Pinhole {
  S fx, fy, cx, cy;
};
using PinholeF = Pinhole<float>;

template <typename S>
struct PhotometricSample {
  S residual = S(0);  // I_cur(warped) - I_ref
  S i_du = S(0);      // current image gradient at the warped point
  S i_dv = S(0);
  Vec3<S> p_cur = Vec3<S>::Zero();  // the warped point, current camera
  S depth_cur = S(0);               // current depth sampled there
};

// Warps and samples; false if the point is behind the camera or falls
// outside what the sampler can interpolate.
template <typename S, typename Sampler>
inline bool photometric_sample(const Vec3<S>& p_ref, S i_ref, const Eigen::Matrix<S, 3, 3>& R_cr,
                               const Vec3<S>& t_cr, const Pinhole<S>& cam, const Sampler& sampler,
                               PhotometricSample<S>& out) {
  out.p_cur = R_cr * p_ref + t_cr;
  if (!(out.p_cur.z() > S(1e-6))) return false;
  const S inv_z = S(1) / out.p_cur.z();
  const S u = cam.fx * out.p_cur.x() * inv_z + cam.cx;
  const S v = cam.fy * out.p_cur.y() * inv_z + cam.cy;
  S i_cur = S(0);
  if (!sampler.sample(u, v, i_cur, out.i_du, out.i_dv, out.depth_cur)) return false;
  out.residual = i_cur - i_ref;
  return true;
}

// The chain rule through sampling, projection and warp:
//   d r / d xi = grad I (1x2) * d pi / d p_cur (2x3) * d p_cur / d xi (3x6),
// with p_cur(xi) = R_cr exp(-xi) p_ref + t_cr, so d p_cur / d xi =
// R_cr [ [p_ref]x  -I ]. With a = R_cr^T (d pi / d p_cur)^T grad I this is
// [ (a x p_ref)^T  -a^T ].
template <typename S>
inline Vec6<S> photometric_jacobian(const Vec3<S>& p_ref, const Eigen::Matrix<S, 3, 3>& R_cr,
                                    const Pinhole<S>& cam, const PhotometricSample<S>& s) {
  const S inv_z = S(1) / s.p_cur.z();
  const S gu = s.i_du * cam.fx * inv_z;
  const S gv = s.i_dv * cam.fy * inv_z;
  const Vec3<S> dpi_t_g(gu, gv, -(gu * s.p_cur.x() + gv * s.p_cur.y()) * inv_z);
  const Vec3<S> a = R_cr.transpose() * dpi_t_g;
  const Vec3<S> c = a.cross(p_ref);
  Vec6<S> J;
  J(0) = c.x(), J(1) = c.y(), J(2) = c.z(), J(3) = -a.x(), J(4) = -a.y(), J(5) = -a.z();
  return J;
}

// ---- Robust weights: Kerl 2013 eq. (10)-(12), the t-distribution --------
// w(r) = (nu + 1) / (nu + (r / sigma)^2)
inline float t_weight(float r, float inv_sigma2, float nu) {
  return (nu + 1.0f) / (nu + r * r * inv_sigma2);
}

// Bilinear sampler over a packed (intensity, d/du, d/dv, depth) texel image,
// row-major with `stride` texels per row, size width x height. Interpolates
// only where all four texels lie inside and have valid depth.
template <typename Texel>
struct BilinearTexelSampler {
  const Texel* data;
  int width, height, stride;

  bool sample(float u, float v, float& i, float& di_du, float& di_dv, float& depth) const {
    if (!(u >= 0.0f && v >= 0.0f && u < float(width - 1) && v < float(height - 1))) return false;
    const int x0 = static_cast<int>(u), y0 = static_cast<int>(v);
    const float ax = u - float(x0), ay = v - float(y0);
    const Texel* t0 = data + static_cast<std::ptrdiff_t>(y0) * stride + x0;
    const Texel* t1 = t0 + stride;
    if (!(t0[0].depth > 0.0f && t0[1].depth > 0.0f && t1[0].depth > 0.0f && t1[1].depth > 0.0f))
      return false;
    const float w00 = (1 - ax) * (1 - ay), w10 = ax * (1 - ay), w01 = (1 - ax) * ay, w11 = ax * ay;
    i = w00 * t0[0].intensity + w10 * t0[1].intensity + w01 * t1[0].intensity + w11 * t1[1].intensity;
    di_du = w00 * t0[0].grad_u + w10 * t0[1].grad_u + w01 * t1[0].grad_u + w11 * t1[1].grad_u;
    di_dv = w00 * t0[0].grad_v + w10 * t0[1].grad_v + w01 * t1[0].grad_v + w11 * t1[1].grad_v;
    depth = w00 * t0[0].depth + w10 * t0[1].depth + w01 * t1[0].depth + w11 * t1[1].depth;
    return true;
  }
};

}  // namespace objscan::odometry
