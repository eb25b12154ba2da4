file(GLOB pipeline_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
objscan_test(pipeline_test SOURCES ${pipeline_tests} DEPS objscan::pipeline objscan::synth objscan::eval objscan::io fmt::fmt)
