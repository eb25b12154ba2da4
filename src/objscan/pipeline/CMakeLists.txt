# pipeline: the fast reconstruction pipeline (objscan reconstruct).
objscan_library(pipeline
  SOURCES handheld.cpp prefetch.cpp reconstruct.cpp report.cpp
  PUBLIC_DEPS objscan::tracking objscan::segment objscan::io objscan::tsdf nlohmann_json::nlohmann_json
  PRIVATE_DEPS fmt::fmt)
