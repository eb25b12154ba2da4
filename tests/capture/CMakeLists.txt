# capture: devices, the recorder, recovery, the live view and tracker, the
# recordings mode, .oni files through OpenNI2 (written by an independent
# test writer, oni_test_file.cpp), and `objscan record` itself: headless,
# killed mid-recording, and its window under Xvfb (record_window_test.cpp).
file(GLOB capture_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
objscan_test(capture_test SOURCES ${capture_tests} capture_testing.cpp oni_test_file.cpp
  DEPS objscan::capture objscan::io objscan::synth objscan::dataset nlohmann_json::nlohmann_json)
if(OBJSCAN_RECORD_WINDOW)
  target_compile_definitions(capture_test PRIVATE OBJSCAN_RECORD_WINDOW=1)
endif()
