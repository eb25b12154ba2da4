file(GLOB segment_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
objscan_test(segment_test SOURCES ${segment_tests} DEPS objscan::segment objscan::synth objscan::io)
