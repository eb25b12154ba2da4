// The integration kernel with AVX2 + FMA: the 8 voxels of a block row are the
// 8 lanes of a register, and the voxel maths are voxel_math.h's templates
// instantiated for the lane type F8 (simd_avx2.h). This file alone is
// compiled with -mavx2 -mfma; what it defines has internal linkage (anonymous
// namespace) except integrate_block_avx2, which is only called after
// cpu_has_avx2(), so no AVX2 code can leak into a generic build's paths (the
// inline lane operators of simd_avx2.h are included by AVX2 files only).
#include <immintrin.h>

#include <cstddef>

#include "objscan/tsdf/integrate_kernel.h"
#include "objscan/tsdf/simd_avx2.h"
#include "objscan/tsdf/voxel_math.h"

namespace objscan::tsdf::detail {

namespace {

using avx2::F8;
using avx2::lane_offsets;
using avx2::M8;
using avx2::unpack_normal;

// 8 channel bytes -> 8 floats, and back (v + 0.5 truncated, as blend_channel).
inline __m256 load_u8(const std::uint8_t* p) {
  return _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p))));
}
inline void store_u8(std::uint8_t* p, __m256 v) {
  const __m256i i = _mm256_cvttps_epi32(_mm256_add_ps(v, _mm256_set1_ps(0.5f)));
  const __m128i w = _mm_packus_epi32(_mm256_castsi256_si128(i), _mm256_extracti128_si256(i, 1));
  _mm_storel_epi64(reinterpret_cast<__m128i*>(p), _mm_packus_epi16(w, w));
}
// 8 fixed-point tsdf values <-> floats (as tsdf_value / quantize_tsdf;
// unchanged values, the kUnobserved marker included, convert back exactly).
inline __m256 load_tsdf(const std::int16_t* p) {
  const __m256i q = _mm256_cvtepi16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)));
  return _mm256_mul_ps(_mm256_cvtepi32_ps(q), _mm256_set1_ps(1.0f / kTsdfScale));
}
inline void store_tsdf(std::int16_t* p, __m256 v) {
  const __m256i q = _mm256_cvtps_epi32(_mm256_mul_ps(v, _mm256_set1_ps(kTsdfScale)));
  const __m128i q16 = _mm_packs_epi32(_mm256_castsi256_si128(q), _mm256_extracti128_si256(q, 1));
  const __m128i zero = _mm_cmpeq_epi16(q16, _mm_setzero_si128());  // -1 where 0: 0 is stored as +1
  _mm_storeu_si128(reinterpret_cast<__m128i*>(p), _mm_sub_epi16(q16, zero));
}
// VoxelBlock::min_tsdf() 16 voxels at a time.
inline std::int16_t block_min_tsdf(const VoxelBlock& b) {
  const __m256i unobserved = _mm256_set1_epi16(kUnobserved), none = _mm256_set1_epi16(kNoSurface);
  __m256i m = none;
  for (int i = 0; i < kBlockVoxels; i += 16) {
    const __m256i v = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(b.tsdf + i));
    m = _mm256_min_epi16(m, _mm256_blendv_epi8(v, none, _mm256_cmpeq_epi16(v, unobserved)));
  }
  __m128i h = _mm_min_epi16(_mm256_castsi256_si128(m), _mm256_extracti128_si256(m, 1));
  h = _mm_min_epi16(h, _mm_shuffle_epi32(h, 0x4e));
  h = _mm_min_epi16(h, _mm_shuffle_epi32(h, 0xb1));
  h = _mm_min_epi16(h, _mm_shufflelo_epi16(h, 0xb1));
  return static_cast<std::int16_t>(_mm_extract_epi16(h, 0));
}

inline __m256 channel(__m256i rgbx, int shift) {
  return _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srli_epi32(rgbx, shift), _mm256_set1_epi32(0xff)));
}

// The blended colour channel of 8 voxels (running mean, kept where !mask).
inline void blend_channel8(std::uint8_t* c, __m256 obs, F8 w, F8 w_obs, F8 inv_total, __m256 mask) {
  const F8 old = load_u8(c);
  const F8 mean = math::running_mean(old, w, F8(obs), w_obs, inv_total);
  store_u8(c, _mm256_blendv_ps(old.v, mean.v, mask));
}

struct Row {
  F8 x{0.0f}, y{0.0f}, z{0.0f};  // camera-frame positions of the row's 8 voxels
};

// A row between the stages (integrate_slice).
struct RowState {
  __m256 mask;     // lanes still to update
  __m256i pixel;   // their pixels
  __m256 e_raw;    // the pixels' plane offsets (negated near contours, NaN: no depth)
  __m256i normal;  // their packed normals
  __m256i rgbx;    // and colours
};

// Projects the row's voxels; false if none lands in the image.
inline bool project(const IntegrateParams& p, const Row& row, RowState& s) {
  const F8 inv_z = F8(1.0f) / row.z;
  const F8 u = F8(p.fx) * row.x * inv_z + F8(p.cx), v = F8(p.fy) * row.y * inv_z + F8(p.cy);
  const __m256 half = _mm256_set1_ps(-0.5f);
  __m256 mask = _mm256_and_ps(_mm256_cmp_ps(row.z.v, _mm256_set1_ps(p.depth_min_m), _CMP_GT_OQ),
                              _mm256_and_ps(_mm256_cmp_ps(u.v, half, _CMP_GE_OQ), _mm256_cmp_ps(v.v, half, _CMP_GE_OQ)));
  mask = _mm256_and_ps(mask, _mm256_cmp_ps(u.v, _mm256_set1_ps(static_cast<float>(p.width) - 0.5f), _CMP_LT_OQ));
  s.mask = _mm256_and_ps(mask, _mm256_cmp_ps(v.v, _mm256_set1_ps(static_cast<float>(p.height) - 0.5f), _CMP_LT_OQ));
  if (_mm256_movemask_ps(s.mask) == 0) return false;
  const __m256i ui = _mm256_cvttps_epi32(_mm256_add_ps(u.v, _mm256_set1_ps(0.5f)));
  const __m256i vi = _mm256_cvttps_epi32(_mm256_add_ps(v.v, _mm256_set1_ps(0.5f)));
  s.pixel = _mm256_add_epi32(_mm256_mullo_epi32(vi, _mm256_set1_epi32(p.stride)), ui);
  return true;
}

// The planes of the row's pixels, one 16-byte PixelPlane (e, packed normal,
// rgbx, unused) per lane, loaded two lanes to a register and transposed.
// Scalar loads, not vpgatherdd / vpgatherdq: on the AMD Zen 4 this was
// measured on, gathers made the whole kernel ~15% slower (bench_tsdf
// BM_Integrate). Lanes out of the mask load pixel 0's plane (there is always
// one); the mask keeps them out of every store.
inline void gather_planes(const IntegrateParams& p, RowState& s) {
  static_assert(sizeof(PixelPlane) == 16 && offsetof(PixelPlane, e) == 0 && offsetof(PixelPlane, normal) == 4 &&
                offsetof(PixelPlane, rgbx) == 8);
  alignas(32) int idx[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(idx), _mm256_and_si256(s.pixel, _mm256_castps_si256(s.mask)));
  const auto* planes = reinterpret_cast<const __m128i*>(p.planes);
  auto pair = [&](int k) {  // lanes k | k + 4
    const __m256i lo = _mm256_castsi128_si256(_mm_load_si128(planes + idx[k]));
    return _mm256_castsi256_ps(_mm256_inserti128_si256(lo, _mm_load_si128(planes + idx[k + 4]), 1));
  };
  const __m256 a = pair(0), b = pair(1), c = pair(2), d = pair(3);
  const __m256 ab_lo = _mm256_unpacklo_ps(a, b), cd_lo = _mm256_unpacklo_ps(c, d);  // e0 e1 n0 n1, e2 e3 n2 n3
  const __m256 ab_hi = _mm256_unpackhi_ps(a, b), cd_hi = _mm256_unpackhi_ps(c, d);  // c0 c1 x x, c2 c3 x x
  s.e_raw = _mm256_shuffle_ps(ab_lo, cd_lo, _MM_SHUFFLE(1, 0, 1, 0));
  s.normal = _mm256_castps_si256(_mm256_shuffle_ps(ab_lo, cd_lo, _MM_SHUFFLE(3, 2, 3, 2)));
  s.rgbx = _mm256_castps_si256(_mm256_shuffle_ps(ab_hi, cd_hi, _MM_SHUFFLE(1, 0, 1, 0)));
  s.mask = _mm256_and_ps(s.mask, _mm256_cmp_ps(s.e_raw, s.e_raw, _CMP_ORD_Q));  // NaN: no depth
}

// Fuses the row's voxels (starting at voxel index i) with their planes.
// always_inline: GCC would call it, and then reload the row's constants.
[[gnu::always_inline]] inline void fuse_row(const IntegrateParams& p, const Row& row, RowState& s, VoxelBlock& b, int i) {
  const F8 e = _mm256_andnot_ps(_mm256_set1_ps(-0.0f), s.e_raw);
  const F8 sdf = math::plane_distance(unpack_normal(s.normal, 0), unpack_normal(s.normal, 1),
                                      unpack_normal(s.normal, 2), e, row.x, row.y, row.z);
  const __m256 mask = _mm256_and_ps(s.mask, math::in_band(sdf, e, row.z, F8(p.trunc_m)).v);
  if (_mm256_movemask_ps(mask) == 0) return;
  const F8 obs = math::truncated_sdf(sdf, F8(p.inv_trunc));
  const F8 w_obs = math::observation_weight(M8{_mm256_cmp_ps(s.e_raw, _mm256_setzero_ps(), _CMP_LT_OQ)}, obs,
                                            F8(p.contour_weight), F8(p.dropoff_slope), F8(p.dropoff_min));
  const F8 w = _mm256_loadu_ps(b.weight + i), tsdf = load_tsdf(b.tsdf + i);
  const F8 inv_total = F8(1.0f) / (w + w_obs);
  const F8 fused = math::running_mean(tsdf, w, obs, w_obs, inv_total);
  const F8 w_new = math::accumulate_weight(w, w_obs, F8(p.max_weight));
  store_tsdf(b.tsdf + i, _mm256_blendv_ps(tsdf.v, fused.v, mask));
  _mm256_storeu_ps(b.weight + i, _mm256_blendv_ps(w.v, w_new.v, mask));
  if (!p.color) return;
  blend_channel8(b.r + i, channel(s.rgbx, 0), w, w_obs, inv_total, mask);
  blend_channel8(b.g + i, channel(s.rgbx, 8), w, w_obs, inv_total, mask);
  blend_channel8(b.b + i, channel(s.rgbx, 16), w, w_obs, inv_total, mask);
}

// The 8 rows of slice z (voxels with that z), stage by stage: all 8
// projections, then all 8 rows' pixel loads, then the updates, so that the
// pixel loads (cache misses, mostly) are in flight together; two rows at a
// time were ~20% slower (bench_tsdf BM_Integrate/0/0 fuse_ms).
inline void integrate_slice(const IntegrateParams& p, const Row (&rows)[kBlockSide], VoxelBlock& b, int z) {
  RowState s[kBlockSide];
  bool in[kBlockSide];
  for (int y = 0; y < kBlockSide; ++y) in[y] = project(p, rows[y], s[y]);
  for (int y = 0; y < kBlockSide; ++y)
    if (in[y]) gather_planes(p, s[y]);
  for (int y = 0; y < kBlockSide; ++y)
    if (in[y]) fuse_row(p, rows[y], s[y], b, voxel_index(0, y, z));
}

// Asks for slice z (the voxels with that z) of the block to be updated next:
// blocks are far apart in memory, and the hardware prefetcher only follows
// each block's arrays once it is inside them (10-15% of the kernel's time).
// always_inline: GCC deems a function of prefetches alone free of side
// effects and deletes its calls (pure-const analysis).
[[gnu::always_inline]] inline void prefetch_slice(const VoxelBlock* next, int z) {
  constexpr int kSlice = kBlockSide * kBlockSide;
  const char* tsdf = reinterpret_cast<const char*>(next->tsdf + kSlice * z);  // 2 cache lines
  const char* weight = reinterpret_cast<const char*>(next->weight + kSlice * z);  // 4 lines
  _mm_prefetch(tsdf, _MM_HINT_T0);
  _mm_prefetch(tsdf + 64, _MM_HINT_T0);
  for (int k = 0; k < 4; ++k) _mm_prefetch(weight + 64 * k, _MM_HINT_T0);
  _mm_prefetch(reinterpret_cast<const char*>(next->r + kSlice * z), _MM_HINT_T0);  // 1 line each
  _mm_prefetch(reinterpret_cast<const char*>(next->g + kSlice * z), _MM_HINT_T0);
  _mm_prefetch(reinterpret_cast<const char*>(next->b + kSlice * z), _MM_HINT_T0);
}

}  // namespace

std::int16_t integrate_block_avx2(const IntegrateParams& p, const int coords[3], VoxelBlock& block,
                                  const VoxelBlock* next) {
  const float s = p.voxel_m * kBlockSide, v = p.voxel_m;
  const float ox = coords[0] * s, oy = coords[1] * s, oz = coords[2] * s;
  const float base[3] = {p.r[0] * ox + p.r[1] * oy + p.r[2] * oz + p.t[0],
                         p.r[3] * ox + p.r[4] * oy + p.r[5] * oz + p.t[1],
                         p.r[6] * ox + p.r[7] * oy + p.r[8] * oz + p.t[2]};
  const F8 lane = F8(lane_offsets()) * F8(v);
  const F8 step_x = lane * F8(p.r[0]), step_y = lane * F8(p.r[3]), step_z = lane * F8(p.r[6]);
  auto row_at = [&](int y, int z) {
    const float fy = static_cast<float>(y) * v, fz = static_cast<float>(z) * v;
    return Row{F8(base[0] + p.r[1] * fy + p.r[2] * fz) + step_x, F8(base[1] + p.r[4] * fy + p.r[5] * fz) + step_y,
               F8(base[2] + p.r[7] * fy + p.r[8] * fz) + step_z};
  };
  for (int z = 0; z < kBlockSide; ++z) {
    if (next != nullptr) prefetch_slice(next, z);
    Row rows[kBlockSide];
    for (int y = 0; y < kBlockSide; ++y) rows[y] = row_at(y, z);
    integrate_slice(p, rows, block, z);
  }
  return block_min_tsdf(block);
}

}  // namespace objscan::tsdf::detail
