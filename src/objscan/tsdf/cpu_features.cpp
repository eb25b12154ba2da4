// Which SIMD paths this CPU can run.
#include "objscan/tsdf/cpu_features.h"

#include "objscan/tsdf/integrate_kernel.h"

namespace objscan::tsdf::detail {

#if defined(OBJSCAN_TSDF_AVX2)
bool cpu_has_avx2() {
  static const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return has;
}
#else
bool cpu_has_avx2() { return false; }
std::int16_t integrate_block_avx2(const IntegrateParams& p, const int coords[3], VoxelBlock& block,
                                  const VoxelBlock* /*next*/) {
  return integrate_block_scalar(p, coords, block);
}
#endif

}  // namespace objscan::tsdf::detail
