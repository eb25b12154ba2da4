file(GLOB hifi_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
objscan_test(hifi_test SOURCES ${hifi_tests} DEPS objscan::hifi objscan::pipeline objscan::synth objscan::eval objscan::io)
