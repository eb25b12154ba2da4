# scene: stages 2-4 of the high-fidelity pipeline (Choi, Zhou, Koltun 2015;
# Open3D register_fragments / refine_registration): fragment pairs registered
# (adjacent by ICP, others by FPFH + RANSAC / FGR), the fragment pose graph
# optimised with line processes, the kept edges refined by multi-scale ICP.
objscan_library(scene
  SOURCES options.cpp preprocess.cpp pair_registration.cpp graph.cpp register_fragments.cpp
          refine_registration.cpp
  PUBLIC_DEPS objscan::core objscan::registration objscan::posegraph nlohmann_json::nlohmann_json)
