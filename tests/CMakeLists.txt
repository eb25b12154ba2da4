add_library(objscan_testing STATIC testing/testing.cpp)
target_include_directories(objscan_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(objscan_testing PUBLIC objscan::core GTest::gtest GTest::gmock)
target_compile_definitions(objscan_testing PRIVATE OBJSCAN_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}"
  OBJSCAN_BINARY_DEFAULT="$<TARGET_FILE:objscan>")

# Tests mirror src/objscan/<layer> (CLI tests sit with the layer they exercise).
foreach(layer core io synth segment eval registration posegraph scene tsdf odometry tracking pipeline hifi dataset capture inspect site commands)
  add_subdirectory(${layer})
endforeach()
# The Python module (python/), when it is built.
add_subdirectory(python)
