# eval: trajectory error (ATE/RPE, TUM conventions) and mesh accuracy /
# completeness / F-score (Tanks and Temples).
objscan_library(eval
  SOURCES alignment.cpp association.cpp consistency.cpp ground_truth.cpp mesh_eval.cpp nearest_distance.cpp reference_surface.cpp report.cpp
          rpe.cpp stats.cpp surface_sampling.cpp svg_plot.cpp trajectory_eval.cpp
  PUBLIC_DEPS objscan::io objscan::synth objscan::tsdf nlohmann_json::nlohmann_json
  PRIVATE_DEPS nanoflann::nanoflann)
