# tsdf: voxel-block hash, integration, raycast, marching cubes (core only).
set(tsdf_sources
  allocate.cpp block_hash.cpp block_pool.cpp cpu_features.cpp integrate_scalar.cpp
  marching_cubes.cpp mc_emit.cpp options.cpp pixel_prep.cpp preview.cpp raycast.cpp raycast_march.cpp raycast_bins.cpp
  volume.cpp)
# The AVX2 kernels (integration, pixel preparation) are compiled for AVX2 +
# FMA on their own and chosen at run time (cpu_features.cpp), so the default
# build stays generic x86-64.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  list(APPEND tsdf_sources integrate_avx2.cpp pixel_prep_avx2.cpp)
  # No FMA contraction, here or in the scalar kernels: both paths then give
  # bit-identical results, which do not depend on the CPU.
  set_source_files_properties(integrate_avx2.cpp pixel_prep_avx2.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx2;-mfma;-ffp-contract=off")
  set(tsdf_avx2 ON)
endif()
set_source_files_properties(integrate_scalar.cpp pixel_prep.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
objscan_library(tsdf
  SOURCES ${tsdf_sources}
  PUBLIC_DEPS objscan::core)
if(tsdf_avx2)
  target_compile_definitions(objscan_tsdf PRIVATE OBJSCAN_TSDF_AVX2=1)
  # The fallbacks of a build without the AVX2 kernels (cpu_features.cpp,
  # pixel_prep.cpp without OBJSCAN_TSDF_AVX2) are compiled here too, so that
  # they keep matching their declarations: -Werror=missing-declarations stops
  # a definition that declares a new overload instead (it would not link there).
  add_library(objscan_tsdf_generic_check OBJECT cpu_features.cpp pixel_prep.cpp)
  target_link_libraries(objscan_tsdf_generic_check PRIVATE objscan::core)
  target_include_directories(objscan_tsdf_generic_check PRIVATE ${PROJECT_SOURCE_DIR}/src)
  objscan_target_options(objscan_tsdf_generic_check)
  target_compile_options(objscan_tsdf_generic_check PRIVATE -Werror=missing-declarations -ffp-contract=off)
endif()
