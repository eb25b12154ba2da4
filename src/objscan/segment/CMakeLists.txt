# segment: handheld scans seen by a still camera (issue 21): the static
# background learned per pixel, the object's pixels in each frame (hands
# removed by skin colour, geometry and the previous frame), the masks as
# PNG, and the detection of the scan's mode (stationary or handheld).
objscan_library(segment
  SOURCES background.cpp masks.cpp mode.cpp regions.cpp segmenter.cpp skin.cpp
  PUBLIC_DEPS objscan::io objscan::core nlohmann_json::nlohmann_json
  PRIVATE_DEPS fmt::fmt)
