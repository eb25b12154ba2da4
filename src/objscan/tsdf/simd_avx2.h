// The AVX2 lane types of the tsdf kernels (internal): F8 (8 floats) and M8
// (8 lane masks), with the operators and overloads that voxel_math.h's
// templates need, so that one template is both the scalar kernel's maths and
// the AVX2 one's. Include only from files compiled with -mavx2 -mfma
// -ffp-contract=off (integrate_avx2.cpp, pixel_prep_avx2.cpp): no FMA is
// formed, so every lane rounds as the scalar code does.
#pragma once

#include <immintrin.h>

#include <cstdint>

namespace objscan::tsdf::detail::avx2 {

struct F8 {
  __m256 v;
  F8(__m256 x) : v(x) {}  // NOLINT: implicit, like a float
  explicit F8(float s) : v(_mm256_set1_ps(s)) {}
};
inline F8 operator+(F8 a, F8 b) { return _mm256_add_ps(a.v, b.v); }
inline F8 operator-(F8 a, F8 b) { return _mm256_sub_ps(a.v, b.v); }
inline F8 operator-(F8 a) { return _mm256_xor_ps(a.v, _mm256_set1_ps(-0.0f)); }
inline F8 operator*(F8 a, F8 b) { return _mm256_mul_ps(a.v, b.v); }
inline F8 operator/(F8 a, F8 b) { return _mm256_div_ps(a.v, b.v); }
inline F8 min_of(F8 a, F8 b) { return _mm256_min_ps(a.v, b.v); }
inline F8 max_of(F8 a, F8 b) { return _mm256_max_ps(a.v, b.v); }
inline F8 abs_of(F8 a) { return _mm256_andnot_ps(_mm256_set1_ps(-0.0f), a.v); }
inline F8 sqrt_of(F8 a) { return _mm256_sqrt_ps(a.v); }

struct M8 {  // a lane mask (all bits set = true)
  __m256 v;
};
inline M8 operator&&(M8 a, M8 b) { return {_mm256_and_ps(a.v, b.v)}; }
inline M8 operator||(M8 a, M8 b) { return {_mm256_or_ps(a.v, b.v)}; }
inline M8 operator!(M8 a) { return {_mm256_xor_ps(a.v, _mm256_castsi256_ps(_mm256_set1_epi32(-1)))}; }
// Ordered comparisons: false where a lane is NaN, as for float.
inline M8 operator>=(F8 a, F8 b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_GE_OQ)}; }
inline M8 operator>(F8 a, F8 b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_GT_OQ)}; }
inline M8 operator<=(F8 a, F8 b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_LE_OQ)}; }
inline M8 operator<(F8 a, F8 b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_LT_OQ)}; }
inline F8 select(M8 m, F8 a, F8 b) { return _mm256_blendv_ps(b.v, a.v, m.v); }
inline __m256i select(M8 m, __m256i a, __m256i b) {
  return _mm256_castps_si256(_mm256_blendv_ps(_mm256_castsi256_ps(b), _mm256_castsi256_ps(a), m.v));
}

inline __m256 lane_offsets() { return _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7); }

// Component k of 8 packed normals (as math::unpack_normal).
inline F8 unpack_normal(__m256i w, int k) {
  const __m128i left = _mm_cvtsi32_si128(22 - 10 * k), right = _mm_cvtsi32_si128(22);
  return _mm256_mul_ps(_mm256_cvtepi32_ps(_mm256_sra_epi32(_mm256_sll_epi32(w, left), right)),
                       _mm256_set1_ps(1.0f / 511.0f));
}

// 8 normals packed (as math::pack_normal, for components in [-1, 1]).
inline __m256i pack_normal(F8 x, F8 y, F8 z) {
  auto q = [](F8 v) {  // round half away from zero
    const F8 s = v * F8(511.0f);
    const F8 half = select(s < F8(0.0f), F8(-0.5f), F8(0.5f));
    return _mm256_and_si256(_mm256_cvttps_epi32((s + half).v), _mm256_set1_epi32(1023));
  };
  return _mm256_or_si256(q(x), _mm256_or_si256(_mm256_slli_epi32(q(y), 10), _mm256_slli_epi32(q(z), 20)));
}

}  // namespace objscan::tsdf::detail::avx2
