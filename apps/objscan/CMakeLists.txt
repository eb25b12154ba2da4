# The objscan CLI: one file per subcommand, the table in subcommands.cpp.
configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/version.h @ONLY)
add_executable(objscan
  main.cpp subcommands.cpp frame_selection.cpp version.cpp
  info.cpp synth.cpp eval.cpp integrate.cpp reconstruct.cpp reconstruct_hifi.cpp
  dataset.cpp dataset_batch.cpp dataset_catalog.cpp dataset_download.cpp dataset_screen.cpp)
target_include_directories(objscan PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(objscan PRIVATE
  objscan::core objscan::io objscan::synth objscan::eval objscan::tsdf objscan::pipeline objscan::hifi objscan::dataset
  CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
objscan_target_options(objscan)
