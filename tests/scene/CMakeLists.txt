objscan_test(scene_test
  SOURCES scene_test.cpp scene_pairs_test.cpp scene_lost_border_test.cpp
  DEPS objscan::scene objscan::synth)
