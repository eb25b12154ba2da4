// Per-pair maths of FPFH (Rusu, Blodow, Beetz, "Fast Point Feature
// Histograms (FPFH) for 3D registration", ICRA 2009), exactly as Open3D's
// ComputePairFeatures / ComputeSPFHFeature so that histograms compare.
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace objscan::registration {

inline constexpr int kFpfhBinsPerFeature = 11;
inline constexpr int kFpfhDims = 3 * kFpfhBinsPerFeature;  // 33

// Open3D's test acos(|a1|) > acos(|a2|). acos decreases with slope <= -1, so
// it equals |a1| < |a2| except in near-ties, where acos may round both to the
// same value (coplanar neighbours: a1 ~ a2 ~ 0) and only the exact test agrees.
inline bool swap_pair_roles(double a1, double a2) {
  const double x = std::abs(a1), y = std::abs(a2);
  if (y - x > 1e-9) return true;
  if (x - y > 1e-9) return false;
  return std::acos(x) > std::acos(y);
}

// The Darboux-frame features of a point pair (Sec. III of Rusu 2009, Eq. (1)
// of Rusu 2008): f[0] = theta (atan2), f[1] = alpha = v . n2,
// f[2] = phi = u . d / |d|, f[3] = |d|. The source of the pair is the point
// whose normal makes the smaller angle with the line (Open3D's choice).
// All zero for coincident points or a degenerate frame.
inline Eigen::Vector4d pair_features(const Eigen::Vector3d& p1, const Eigen::Vector3d& n1,
                                     const Eigen::Vector3d& p2, const Eigen::Vector3d& n2) {
  Eigen::Vector3d d = p2 - p1;
  const double len = d.norm();
  if (len == 0.0) return Eigen::Vector4d::Zero();
  const double a1 = n1.dot(d) / len, a2 = n2.dot(d) / len;
  Eigen::Vector3d u = n1, m = n2;
  double phi = a1;
  if (swap_pair_roles(a1, a2)) {
    u = n2;
    m = n1;
    d = -d;
    phi = -a2;
  }
  Eigen::Vector3d v = d.cross(u);
  const double vn = v.norm();
  if (vn == 0.0) return Eigen::Vector4d::Zero();
  v /= vn;
  const Eigen::Vector3d w = u.cross(v);
  return {std::atan2(w.dot(m), u.dot(m)), v.dot(m), phi, len};
}

// The bins (0..10 in each of the three 11-bin sub-histograms) of a pair.
inline Eigen::Vector3i pair_bins(const Eigen::Vector4d& f) {
  constexpr double kPi = 3.14159265358979323846;
  const auto clamp_bin = [](double x) { return std::clamp(static_cast<int>(std::floor(x)), 0, kFpfhBinsPerFeature - 1); };
  return {clamp_bin(kFpfhBinsPerFeature * (f[0] + kPi) / (2.0 * kPi)),
          clamp_bin(kFpfhBinsPerFeature * (f[1] + 1.0) * 0.5),
          clamp_bin(kFpfhBinsPerFeature * (f[2] + 1.0) * 0.5)};
}

// atan2 in float to within 3e-7 rad (about an ulp at pi): the odd polynomial of degree
// 17 for atan on [0, 1] (Abramowitz and Stegun 4.4.49, |error| <= 2e-8),
// folded to the octants. Branch-light, no libm call.
inline float atan2_approx(float y, float x) {
  constexpr float kPi = 3.14159265358979323846f, kHalfPi = 1.57079632679489661923f;
  const float ax = std::abs(x), ay = std::abs(y);
  const float hi = std::max(ax, ay), lo = std::min(ax, ay);
  if (hi == 0.0f) return std::signbit(x) ? std::copysign(kPi, y) : std::copysign(0.0f, y);
  const float z = lo / hi, z2 = z * z;
  float a = 0.0028662257f;
  a = a * z2 - 0.0161657367f;
  a = a * z2 + 0.0429096138f;
  a = a * z2 - 0.0752896400f;
  a = a * z2 + 0.1065626393f;
  a = a * z2 - 0.1420889944f;
  a = a * z2 + 0.1999355085f;
  a = a * z2 - 0.3333314528f;
  a = z + z * z2 * a;                   // atan(lo / hi) in [0, pi / 4]
  if (ay > ax) a = kHalfPi - a;         // second octant
  if (std::signbit(x)) a = kPi - a;     // left half-plane
  return std::copysign(a, y);
}

// The three bins of a pair (as pair_bins(pair_features(...))) in float with
// atan2_approx: the same bins except for pairs whose feature lies within
// float rounding (~3e-7) of a bin edge or whose roles tie within rounding.
inline Eigen::Vector3i pair_bins_fast(const Eigen::Vector3f& p1, const Eigen::Vector3f& n1, const Eigen::Vector3f& p2,
                                      const Eigen::Vector3f& n2) {
  constexpr float kBins = kFpfhBinsPerFeature, kInvTwoPi = 0.159154943091895335769f, kPi = 3.14159265358979323846f;
  const auto bin = [](float x) { return std::min(static_cast<int>(std::max(x, 0.0f)), kFpfhBinsPerFeature - 1); };
  Eigen::Vector3f d = p2 - p1;
  const float len2 = d.squaredNorm();
  if (len2 == 0.0f) return Eigen::Vector3i::Constant(kFpfhBinsPerFeature / 2);  // all-zero features
  const float inv_len = 1.0f / std::sqrt(len2);
  const float a1 = n1.dot(d) * inv_len, a2 = n2.dot(d) * inv_len;
  // Open3D's acos(|a1|) > acos(|a2|), i.e. |a1| < |a2|: n2 becomes the source.
  const bool swap = std::abs(a1) < std::abs(a2);
  const Eigen::Vector3f& u = swap ? n2 : n1;
  const Eigen::Vector3f& m = swap ? n1 : n2;
  if (swap) d = -d;
  const float phi = swap ? -a2 : a1;
  Eigen::Vector3f v = d.cross(u);
  const float vn2 = v.squaredNorm();
  if (vn2 == 0.0f) return Eigen::Vector3i::Constant(kFpfhBinsPerFeature / 2);
  v *= 1.0f / std::sqrt(vn2);
  const Eigen::Vector3f w = u.cross(v);
  const float theta = atan2_approx(w.dot(m), u.dot(m));
  return {bin(kBins * (theta + kPi) * kInvTwoPi), bin(kBins * (v.dot(m) + 1.0f) * 0.5f),
          bin(kBins * (phi + 1.0f) * 0.5f)};
}

}  // namespace objscan::registration
