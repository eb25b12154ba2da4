// PixelPrep's row loop with AVX2, 8 pixels at once (pixel_prep_kernel.h):
// the same decisions as prep_pixel (pixel_prep.cpp) made with lane masks,
// and the same maths (voxel_math.h's is_contour, pixel_normal and
// plane_offset on F8), so the planes are bit-identical. Compiled with
// -mavx2 -mfma -ffp-contract=off; only called after cpu_has_avx2().
#include <immintrin.h>

#include <algorithm>
#include <cstddef>
#include <limits>

#include "objscan/tsdf/pixel_prep_kernel.h"
#include "objscan/tsdf/simd_avx2.h"
#include "objscan/tsdf/voxel_math.h"

namespace objscan::tsdf::detail {

namespace {

using avx2::F8;
using avx2::M8;

inline F8 load(const float* p) { return _mm256_loadu_ps(p); }

// The lanes where two sets of packed normals differ.
inline M8 differ(__m256i a, __m256i b) { return !M8{_mm256_castsi256_ps(_mm256_cmpeq_epi32(a, b))}; }

// Lanes (0, 0, 2, 2, 4, 4, 6, 6): each 2x2's shared (even) pixel for both its columns.
inline __m256i even_lanes(__m256i v) { return _mm256_shuffle_epi32(v, _MM_SHUFFLE(2, 2, 0, 0)); }
inline F8 even_lanes(F8 v) { return _mm256_shuffle_ps(v.v, v.v, _MM_SHUFFLE(2, 2, 0, 0)); }

// The packed normals of the even ones of 8 consecutive planes, each twice
// (as even_lanes of all 8): one plane per 128-bit half of a 256-bit load.
inline __m256i load_even_normals(const PixelPlane* p) {
  static_assert(sizeof(PixelPlane) == 16 && offsetof(PixelPlane, normal) == 4);
  auto pair = [p](int i) { return _mm256_loadu_ps(reinterpret_cast<const float*>(p + i)); };  // planes i, i + 1
  constexpr int kNormal = _MM_SHUFFLE(1, 1, 1, 1);
  const __m256 n02 = _mm256_shuffle_ps(pair(0), pair(2), kNormal);  // n0 n0 n2 n2 | n1 n1 n3 n3
  const __m256 n46 = _mm256_shuffle_ps(pair(4), pair(6), kNormal);  // n4 n4 n6 n6 | n5 n5 n7 n7
  return _mm256_castps_si256(_mm256_permute2f128_ps(n02, n46, 0x20));
}

// 8 pixels' colours (24 bytes from c) as rgbx words (pack_rgbx), in 16-byte
// loads that end at the last pixel's last byte.
inline __m256i load_rgbx(const Rgb8* c) {
  static_assert(sizeof(Rgb8) == 3);
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(c);
  const __m128i lo = _mm_loadu_si128(reinterpret_cast<const __m128i*>(bytes));      // pixels 0-3 at byte 0
  const __m128i hi = _mm_loadu_si128(reinterpret_cast<const __m128i*>(bytes + 8));  // pixels 4-7 at byte 4
  const __m128i spread_lo = _mm_setr_epi8(0, 1, 2, -1, 3, 4, 5, -1, 6, 7, 8, -1, 9, 10, 11, -1);
  const __m128i spread_hi = _mm_setr_epi8(4, 5, 6, -1, 7, 8, 9, -1, 10, 11, 12, -1, 13, 14, 15, -1);
  return _mm256_setr_m128i(_mm_shuffle_epi8(lo, spread_lo), _mm_shuffle_epi8(hi, spread_hi));
}

// Stores 8 planes (e, normal, rgbx; unused 0).
inline void store_planes(PixelPlane* p, F8 e, __m256i n, __m256i rgbx) {
  static_assert(sizeof(PixelPlane) == 16 && offsetof(PixelPlane, e) == 0 && offsetof(PixelPlane, normal) == 4 &&
                offsetof(PixelPlane, rgbx) == 8);
  const __m256i zero = _mm256_setzero_si256();
  const __m256i lo = _mm256_unpacklo_epi32(_mm256_castps_si256(e.v), n);  // e n of pixels 0 1 | 4 5
  const __m256i hi = _mm256_unpackhi_epi32(_mm256_castps_si256(e.v), n);  // 2 3 | 6 7
  const __m256i c_lo = _mm256_unpacklo_epi32(rgbx, zero), c_hi = _mm256_unpackhi_epi32(rgbx, zero);  // rgbx 0
  const __m256i p04 = _mm256_unpacklo_epi64(lo, c_lo), p15 = _mm256_unpackhi_epi64(lo, c_lo);
  const __m256i p26 = _mm256_unpacklo_epi64(hi, c_hi), p37 = _mm256_unpackhi_epi64(hi, c_hi);
  auto* out = reinterpret_cast<__m256i*>(p);
  _mm256_storeu_si256(out + 0, _mm256_permute2x128_si256(p04, p15, 0x20));
  _mm256_storeu_si256(out + 1, _mm256_permute2x128_si256(p26, p37, 0x20));
  _mm256_storeu_si256(out + 2, _mm256_permute2x128_si256(p04, p15, 0x31));
  _mm256_storeu_si256(out + 3, _mm256_permute2x128_si256(p26, p37, 0x31));
}

// tile_min[0] and [1] lowered to the smallest contour depth of lanes 0-3 and 4-7.
inline void lower_tile_min(float* tile_min, F8 contour_depth) {
  __m256 m = _mm256_min_ps(contour_depth.v, _mm256_shuffle_ps(contour_depth.v, contour_depth.v, _MM_SHUFFLE(1, 0, 3, 2)));
  m = _mm256_min_ps(m, _mm256_shuffle_ps(m, m, _MM_SHUFFLE(2, 3, 0, 1)));
  tile_min[0] = std::min(tile_min[0], _mm256_cvtss_f32(m));
  tile_min[1] = std::min(tile_min[1], _mm_cvtss_f32(_mm256_extractf128_ps(m, 1)));
}

// The plane offsets of 8 pixels for packed normals n.
inline F8 offsets(__m256i n, F8 a0, F8 b0, F8 d0) {
  return math::plane_offset(avx2::unpack_normal(n, 0), avx2::unpack_normal(n, 1), avx2::unpack_normal(n, 2), a0, b0,
                            d0);
}

}  // namespace

void prep_span_avx2(const PrepRow& r, int x0, int x1) {
  static_assert(kContourTilePx == 4, "lanes 0-3 and 4-7 are one contour tile each");
  const PixelPrepOptions& o = r.options;
  const __m256i projective = _mm256_set1_epi32(static_cast<int>(math::pack_normal(0.0f, 0.0f, -1.0f)));
  const F8 zero(0.0f), inf(std::numeric_limits<float>::infinity());
  const F8 nan(std::numeric_limits<float>::quiet_NaN());
  const bool even_row = (r.y & 1) == 0;
  // Even rows estimate the normals of their even pixels (the 2x2s' shared ones).
  const M8 is_ref{even_row ? _mm256_castsi256_ps(_mm256_setr_epi32(-1, 0, -1, 0, -1, 0, -1, 0)) : _mm256_setzero_ps()};
  for (int x = x0; x < x1; x += 8) {
    const F8 d0 = load(r.row + x), dl = load(r.row + x - 1), dr = load(r.row + x + 1);
    const F8 du = r.up ? load(r.up + x) : zero, dd = r.down ? load(r.down + x) : zero;
    const M8 valid = d0 >= F8(o.depth_min_m) && d0 <= F8(o.depth_max_m);
    if (o.flag_contours) {
      const M8 contour = valid && math::is_contour(d0, dl, dr, du, dd, F8(o.sdf_trunc_m));
      lower_tile_min(r.tile_min + x / kContourTilePx, select(contour, d0, inf));
    }
    F8 e = d0;
    __m256i n = projective;
    if (o.point_to_plane) {
      const F8 a0 = (F8(static_cast<float>(x)) + F8(avx2::lane_offsets()) - F8(r.cx)) * F8(r.ifx), b0(r.b0);
      F8 m[3] = {zero, zero, zero};
      const M8 estimated = math::pixel_normal(dl, d0, dr, du, dd, a0, b0, F8(r.ifx), F8(r.ify), m);
      const __m256i own = avx2::pack_normal(m[0], m[1], m[2]);
      const F8 own_e = offsets(own, a0, b0, d0);
      const M8 own_ok = valid && estimated && own_e > zero;
      e = select(own_ok, own_e, d0);
      n = select(own_ok, own, projective);
      // The 2x2's shared normal: this row's even lanes, or the row above's planes.
      const __m256i ref = even_row ? even_lanes(n) : load_even_normals(r.ref_out + x);
      const F8 ref_d = even_lanes(load(r.ref_row + x));
      const F8 ref_e = offsets(ref, a0, b0, d0);
      const M8 use_ref = !is_ref && differ(ref, projective) && math::valid_step(ref_d, d0) && ref_e > zero;
      e = select(use_ref, ref_e, e);
      n = select(use_ref, ref, n);
    }
    const __m256i rgbx = r.color != nullptr ? load_rgbx(r.color + x) : _mm256_setzero_si256();
    store_planes(r.out + x, select(valid, e, nan), select(valid, n, projective), rgbx);
  }
}

}  // namespace objscan::tsdf::detail
