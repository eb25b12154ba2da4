// The per-voxel and per-pixel maths of TSDF fusion, written once. Every
// function is a small inline template on plain numbers: T = float here, a
// SIMD lane type in integrate_avx2.cpp, and it would compile as-is in a CUDA
// kernel (no virtual calls, no containers, no exceptions). T needs + - * /,
// comparisons, and min_of / select overloads (given here for float).
#pragma once

#include <cmath>
#include <cstdint>

namespace objscan::tsdf::math {

inline float min_of(float a, float b) { return a < b ? a : b; }
inline float max_of(float a, float b) { return a > b ? a : b; }
inline float select(bool m, float a, float b) { return m ? a : b; }
inline float abs_of(float a) { return std::abs(a); }
inline float sqrt_of(float a) { return std::sqrt(a); }

// The signed distance of a voxel at p (camera frame) from the plane its pixel
// sees, m . p + e (pixel_prep.h): positive in front of the surface. With
// m = (0, 0, -1), e = d it is the projective distance d - z along the optical
// axis (Open3D, KinectFusion); with the surface's normal, the point-to-plane
// distance of Bylow et al. 2013 (exact for planar surfaces).
template <class T>
inline T plane_distance(T mx, T my, T mz, T e, T x, T y, T z) {
  return mx * x + my * y + mz * z + e;
}

// True if the voxel at depth z is at most sdf_trunc behind the plane along its
// own ray (the projective band of KinectFusion, whatever the distance used):
// the ray meets the plane at depth d = e z / (e - sdf), and d - z >= -trunc
// is sdf (z - trunc) + trunc e >= 0 (for e > 0, sdf < e; no division).
template <class T>
inline auto in_band(T sdf_m, T e, T z, T trunc) {
  return sdf_m * (z - trunc) + trunc * e >= T(0.0f);
}

// The truncated, normalised signed distance (Curless & Levoy 1996;
// KinectFusion, Newcombe et al. 2011, eq. 6): 1 in free space, clamped at -1
// behind. Callers skip voxels out of the band (in_band, occluded).
template <class T>
inline T truncated_sdf(T sdf_m, T inv_trunc) {
  return max_of(min_of(sdf_m * inv_trunc, T(1.0f)), T(-1.0f));
}

// A unit normal in 32 bits: three signed 10-bit components (x in bits 0-9,
// y in 10-19, z in 20-29) of round(511 n); (0, 0, -1) is exact.
inline std::uint32_t pack_normal(float x, float y, float z) {
  auto q = [](float v) {  // round half away from zero, |v| <= 1
    const float s = v * 511.0f;
    return static_cast<std::uint32_t>(static_cast<std::int32_t>(s + (s < 0.0f ? -0.5f : 0.5f))) & 1023u;
  };
  return q(x) | (q(y) << 10) | (q(z) << 20);
}
// Component k (0, 1, 2) of a packed normal.
inline float unpack_normal(std::uint32_t w, int k) {
  return static_cast<float>(static_cast<std::int32_t>(w << (22 - 10 * k)) >> 22) * (1.0f / 511.0f);
}

// A neighbour at depth d is on the same surface as a pixel at d0 (not across
// a depth edge): within kMaxJumpFraction of d0 (pixel_prep.h).
inline constexpr float kMaxJumpFraction = 0.1f;
template <class T>
inline auto valid_step(T d, T d0) {
  return d > T(0.0f) && abs_of(d - d0) <= T(kMaxJumpFraction) * d0;
}

// A pixel at depth d0 is on a foreground contour (the near side of a depth
// edge) if a 4-neighbour (dl, dr, du, dd) is farther by more than trunc.
template <class T>
inline auto is_contour(T d0, T dl, T dr, T du, T dd, T trunc) {
  const T d = d0 + trunc;
  return dl > d || dr > d || du > d || dd > d;
}

// The unit normal m (toward the camera) of the surface at a pixel of depth d0
// and normalised image coordinates (a0, b0), from its neighbours' depths left
// and right (dl, dr) and above and below (du, dd), pixels ifx / ify apart in
// a and b: the cross product of the tangents P(+1) - P(-1) along x and y for
// P = d (a, b, 1), one-sided where a neighbour is across an edge. False (the
// mask) where both neighbours of an axis are, or the tangents are parallel.
template <class T>
inline auto pixel_normal(T dl, T d0, T dr, T du, T dd, T a0, T b0, T ifx, T ify, T (&m)[3]) {
  const auto l = valid_step(dl, d0), r = valid_step(dr, d0), u = valid_step(du, d0), d = valid_step(dd, d0);
  // The difference's ends: -1, 0 or +1 pixels along each axis.
  const T xa = select(l, T(-1.0f), T(0.0f)), xb = select(r, T(1.0f), T(0.0f));
  const T ya = select(u, T(-1.0f), T(0.0f)), yb = select(d, T(1.0f), T(0.0f));
  const T dxa = select(l, dl, d0), dxb = select(r, dr, d0), dya = select(u, du, d0), dyb = select(d, dd, d0);
  const T tx0 = dxb * (a0 + xb * ifx) - dxa * (a0 + xa * ifx), tx1 = (dxb - dxa) * b0, tx2 = dxb - dxa;
  const T ty0 = (dyb - dya) * a0, ty1 = dyb * (b0 + yb * ify) - dya * (b0 + ya * ify), ty2 = dyb - dya;
  const T n0 = tx1 * ty2 - tx2 * ty1, n1 = tx2 * ty0 - tx0 * ty2, n2 = tx0 * ty1 - tx1 * ty0;
  const T len = sqrt_of(n0 * n0 + n1 * n1 + n2 * n2);
  // Toward the camera: m . P < 0 for P = d0 (a0, b0, 1).
  const T s = select(n0 * a0 + n1 * b0 + n2 > T(0.0f), T(-1.0f) / len, T(1.0f) / len);
  m[0] = n0 * s;
  m[1] = n1 * s;
  m[2] = n2 * s;
  return (l || r) && (u || d) && len > T(0.0f);
}

// The offset e of the plane m . p + e = 0 through P = d (a, b, 1).
template <class T>
inline T plane_offset(T mx, T my, T mz, T a, T b, T d) {
  return -d * (mx * a + my * b + mz);
}

// The weight of one observation: 1, or contour_weight for free space
// (obs >= 1) seen from a pixel next to a foreground contour (pixel_prep.h).
// Behind the surface the weight also falls, from 1 at obs = 1 / slope - 1
// (one voxel behind) to dropoff_min at obs = -1 (sdf_trunc behind):
// clamp((obs + 1) slope, dropoff_min, 1). slope = 0, dropoff_min = 1: no drop-off.
template <class M, class T>
inline T observation_weight(M near_contour, T obs, T contour_weight, T dropoff_slope, T dropoff_min) {
  const T ramp = max_of(min_of((obs + T(1.0f)) * dropoff_slope, T(1.0f)), dropoff_min);
  return select(near_contour && obs >= T(1.0f), contour_weight, ramp);
}

// Curless & Levoy 1996, eq. (1)-(2): the weighted running mean of a voxel
// value after an observation `obs` of weight w_obs; inv_total is
// 1 / (weight + w_obs), shared by the tsdf and colour channels.
template <class T>
inline T running_mean(T mean, T weight, T obs, T w_obs, T inv_total) {
  return (mean * weight + obs * w_obs) * inv_total;
}

// The accumulated weight after an observation, capped (KinectFusion eq. 12).
template <class T>
inline T accumulate_weight(T weight, T w_obs, T max_weight) {
  return min_of(weight + w_obs, max_weight);
}

// A colour channel's running mean, rounded back to 8 bits.
inline std::uint8_t blend_channel(std::uint8_t mean, float weight, std::uint8_t obs, float w_obs, float inv_total) {
  const float v = running_mean(static_cast<float>(mean), weight, static_cast<float>(obs), w_obs, inv_total);
  return static_cast<std::uint8_t>(v + 0.5f);
}

// The nearest pixel of continuous pixel coordinates u (centres at integers),
// for u in [-0.5, size - 0.5): floor(u + 0.5) by truncation of a positive value.
inline int nearest_pixel(float u) { return static_cast<int>(u + 0.5f); }

// Trilinear interpolation of the 8 corner values c[i] of a cell, corner i at
// offset (i & 1, (i >> 1) & 1, (i >> 2) & 1), at fractions (fx, fy, fz) in [0, 1].
template <class T>
inline T trilinear(const T* c, T fx, T fy, T fz) {
  const T x00 = c[0] + (c[1] - c[0]) * fx, x10 = c[2] + (c[3] - c[2]) * fx;
  const T x01 = c[4] + (c[5] - c[4]) * fx, x11 = c[6] + (c[7] - c[6]) * fx;
  const T y0 = x00 + (x10 - x00) * fy, y1 = x01 + (x11 - x01) * fy;
  return y0 + (y1 - y0) * fz;
}

// The gradient of that trilinear interpolant with respect to (fx, fy, fz)
// (per voxel; divide by the voxel size for metres).
template <class T>
inline void trilinear_gradient(const T* c, T fx, T fy, T fz, T* g) {
  const T ux = T(1.0f) - fx, uy = T(1.0f) - fy, uz = T(1.0f) - fz;
  g[0] = ((c[1] - c[0]) * uy + (c[3] - c[2]) * fy) * uz + ((c[5] - c[4]) * uy + (c[7] - c[6]) * fy) * fz;
  g[1] = ((c[2] - c[0]) * ux + (c[3] - c[1]) * fx) * uz + ((c[6] - c[4]) * ux + (c[7] - c[5]) * fx) * fz;
  g[2] = ((c[4] - c[0]) * ux + (c[5] - c[1]) * fx) * uy + ((c[6] - c[2]) * ux + (c[7] - c[3]) * fx) * fy;
}

// Where the linear interpolant between f0 (at 0) and f1 (at 1) crosses zero;
// f0 and f1 have opposite signs (Lorensen & Cline 1987; the raycast's
// zero-crossing refinement, KinectFusion sec. 3.5).
template <class T>
inline T zero_crossing(T f0, T f1) {
  return f0 / (f0 - f1);
}

}  // namespace objscan::tsdf::math
