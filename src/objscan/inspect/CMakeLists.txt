# inspect: quality measures and a verdict of a reconstruction without ground
# truth (consistency of the frames with the model, the tracker's signals, the
# mesh's pieces, holes, doubled surfaces and coverage), and its thumbnail.
objscan_library(inspect
  SOURCES consistency_profile.cpp coverage.cpp folder.cpp ghosting.cpp inspect.cpp mesh_topology.cpp options.cpp
          rasterize.cpp region.cpp surface_samples.cpp thumbnail.cpp tracker_signals.cpp verdict.cpp
  PUBLIC_DEPS objscan::eval objscan::io objscan::core nlohmann_json::nlohmann_json
  PRIVATE_DEPS objscan::registration)
