# inspect tests: the measures on meshes with known answers (topology,
# ghosting, coverage, the rasteriser and thumbnail view), the verdict, the
# tracker's signals, and whole inspections of small synthetic reconstructions
# with injected faults (inspect_cases.h; none of them is a calibration case).
add_library(inspect_cases STATIC inspect_cases.cpp)
target_include_directories(inspect_cases PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(inspect_cases PUBLIC objscan::inspect objscan::pipeline objscan::synth objscan::io objscan::tsdf)
objscan_target_options(inspect_cases)

objscan_test(inspect_test
  SOURCES mesh_topology_test.cpp ghosting_test.cpp coverage_test.cpp region_test.cpp thumbnail_test.cpp verdict_test.cpp
          tracker_signals_test.cpp inspect_cases_test.cpp cli_inspect_test.cpp
  DEPS objscan::inspect objscan::synth inspect_cases)

# The calibration of the verdict's thresholds on labelled cases (not a test:
# minutes on the real recordings; docs/inspection.md has its output).
add_executable(inspect_calibrate calibrate_main.cpp)
target_link_libraries(inspect_calibrate PRIVATE inspect_cases fmt::fmt)
objscan_target_options(inspect_calibrate)
