# hifi: the high-fidelity pipeline (Choi, Zhou, Koltun 2015): fragments,
# scene registration (layer scene), final integration; objscan reconstruct --pipeline hifi.
objscan_library(hifi
  SOURCES options.cpp loop_closure.cpp fragment.cpp fragment_io.cpp frame_cursor.cpp
          stage_fragments.cpp stage_scene.cpp stage_integrate.cpp report.cpp reconstruct.cpp
  PUBLIC_DEPS objscan::scene objscan::pipeline objscan::tracking objscan::io objscan::tsdf objscan::posegraph
              objscan::registration nlohmann_json::nlohmann_json
  PRIVATE_DEPS fmt::fmt)
