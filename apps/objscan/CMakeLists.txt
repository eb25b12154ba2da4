# The objscan CLI: one file per subcommand, the table in subcommands.cpp.
configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/version.h @ONLY)
add_executable(objscan
  main.cpp subcommands.cpp frame_selection.cpp version.cpp
  info.cpp synth.cpp eval.cpp integrate.cpp reconstruct.cpp reconstruct_hifi.cpp
  dataset.cpp dataset_batch.cpp dataset_catalog.cpp dataset_download.cpp dataset_screen.cpp
  dataset_site.cpp inspect.cpp
  record.cpp)
target_include_directories(objscan PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(objscan PRIVATE
  objscan::core objscan::io objscan::synth objscan::segment objscan::eval objscan::tsdf objscan::pipeline objscan::hifi objscan::dataset objscan::inspect objscan::site
  objscan::capture
  objscan::commands
  CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
objscan_target_options(objscan)

# objscan record's window: GLFW + OpenGL 3.3 + Dear ImGui (Debian's libglfw3-dev,
# libgl-dev, libimgui-dev, whose static libimgui.a holds the glfw and opengl3
# backends). Without them record still works headless (--no-window).
find_package(OpenGL)
pkg_check_modules(GLFW3 IMPORTED_TARGET glfw3)
pkg_check_modules(IMGUI IMPORTED_TARGET imgui)
if(OpenGL_FOUND AND GLFW3_FOUND AND IMGUI_FOUND)
  set(OBJSCAN_RECORD_WINDOW ON CACHE INTERNAL "objscan record has its window")
  target_sources(objscan PRIVATE record_window.cpp record_window_capture.cpp record_window_recordings.cpp)
  target_link_libraries(objscan PRIVATE PkgConfig::IMGUI PkgConfig::GLFW3 OpenGL::GL ${CMAKE_DL_LIBS})
  message(STATUS "objscan record: window with GLFW, OpenGL and Dear ImGui")
else()
  set(OBJSCAN_RECORD_WINDOW OFF CACHE INTERNAL "objscan record has its window")
  target_sources(objscan PRIVATE record_window_none.cpp)
  message(STATUS "objscan record: no window (GLFW, OpenGL or Dear ImGui not found: install libglfw3-dev libgl-dev "
                 "libimgui-dev); record works with --no-window")
endif()
