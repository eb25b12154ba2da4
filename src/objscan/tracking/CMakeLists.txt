# tracking: preprocessing, validation and the frame-to-model tracker.
objscan_library(tracking
  SOURCES color_registration.cpp frame_log.cpp preprocess.cpp tracker.cpp validation.cpp
  PUBLIC_DEPS objscan::core objscan::odometry objscan::tsdf
  PRIVATE_DEPS fmt::fmt)
# The bilateral filter's interior loop vectorises (SSE2 of the default x86-64
# target) only without trapping-math: no reassociation, no contraction, so the
# results stay bit-for-bit the same on every CPU.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(preprocess.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
endif()
