// Which SIMD paths this CPU can run (internal).
#pragma once

namespace objscan::tsdf::detail {

// True if this build has the AVX2 kernels (OBJSCAN_TSDF_AVX2: integrate_avx2.cpp,
// pixel_prep_avx2.cpp) and the CPU has AVX2 and FMA; only then may they run.
bool cpu_has_avx2();

}  // namespace objscan::tsdf::detail
