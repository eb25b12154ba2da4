# synth: synthetic scenes, camera paths and a sensor model -> RGB-D sequences
# with exact ground truth (tests, benchmarks, demo). Depends on core only.
objscan_library(synth
  SOURCES texture.cpp primitive.cpp scene.cpp scenes.cpp sample.cpp path.cpp render.cpp
          noise.cpp sequence.cpp handheld.cpp
  PUBLIC_DEPS objscan::core)
