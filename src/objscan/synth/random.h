// Random numbers for the synth module, portable and independent of threads.
//
//   * Counter-based values (hash_uniform, hash_gaussian): a pure function of
//     a key built from (seed, frame, pixel, stream), so a pixel's noise does
//     not depend on evaluation order or thread count.
//   * Sequential values over std::mt19937_64 (uniform01, gaussian): our own
//     transforms, because std::uniform_real_distribution and
//     std::normal_distribution are implementation-defined.
//
// The mixer is core/hash.h's mix64, the splitmix64 finaliser (Steele, Lea, Flood, "Fast splittable
// pseudorandom number generators", OOPSLA 2014).
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

#include "objscan/core/hash.h"

namespace objscan::synth {


// A key from a key and one more value (order matters).
inline std::uint64_t hash_combine(std::uint64_t key, std::uint64_t value) {
  return mix64(mix64(key) ^ value);
}

// The top 53 bits of h as a double in [0, 1).
inline double unit_from_bits(std::uint64_t h) {
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

// Uniform in [0, 1) from a key.
inline double hash_uniform(std::uint64_t key) { return unit_from_bits(mix64(key)); }

// The standard normal quantile (inverse CDF) at u in (0, 1): Acklam's
// rational approximation (relative error < 1.2e-9), without transcendental
// functions in the central 95% (P. J. Acklam, "An algorithm for computing the
// inverse normal cumulative distribution function", 2003).
inline double normal_quantile(double u) {
  constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                          1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                          6.680131188771972e+01,  -1.328068155288572e+01};
  constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                          -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                          3.754408661907416e+00};
  constexpr double kLow = 0.02425;
  if (u < kLow || u > 1.0 - kLow) {  // tails
    const double q = std::sqrt(-2.0 * std::log(u < kLow ? u : 1.0 - u));
    const double z = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
                     ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
    return u < kLow ? z : -z;
  }
  const double q = u - 0.5, r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
}

// Standard normal from a key (the quantile of a uniform in (0, 1)).
inline double hash_gaussian(std::uint64_t key) {
  const double u = (static_cast<double>(mix64(key) >> 11) + 0.5) * 0x1.0p-53;  // (0, 1)
  return normal_quantile(u);
}

// Uniform in [0, 1) from a sequential generator.
inline double uniform01(std::mt19937_64& rng) { return unit_from_bits(rng()); }

inline double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * uniform01(rng);
}

// Standard normal from a sequential generator (Box-Muller, one value per call).
inline double gaussian(std::mt19937_64& rng) {
  const double u1 = 1.0 - uniform01(rng);
  const double u2 = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace objscan::synth
