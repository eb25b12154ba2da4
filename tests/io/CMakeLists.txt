# Three test binaries for io: frames (codecs, readers), recordings (.bag,
# .klg, .sens) and files (PLY, trajectories).
file(GLOB io_frames_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/frames/*_test.cpp)
file(GLOB io_files_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/files/*_test.cpp)
file(GLOB io_recordings_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/recordings/*_test.cpp)
if(io_frames_tests)
  objscan_test(io_frames_test SOURCES ${io_frames_tests} DEPS objscan::io)
endif()
if(io_recordings_tests)
  objscan_test(io_recordings_test SOURCES ${io_recordings_tests} DEPS objscan::io)
endif()
if(io_files_tests)
  objscan_test(io_files_test SOURCES ${io_files_tests} DEPS objscan::io)
endif()
