# Google Benchmarks of the hot stages: one bench_<layer>.cpp per layer.
# Benchmarks that read real frames find ../shared/data next to the source
# tree (OBJSCAN_SOURCE_DIR) and fall back to synthetic frames without it.
function(objscan_layer_benchmark layer)
  objscan_benchmark(bench_${layer} SOURCES bench_${layer}.cpp DEPS ${ARGN})
  target_compile_definitions(bench_${layer} PRIVATE OBJSCAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

objscan_layer_benchmark(io objscan::io)
objscan_layer_benchmark(synth objscan::synth)
objscan_layer_benchmark(eval objscan::eval)
objscan_layer_benchmark(dataset objscan::dataset)
# Integrate / raycast / marching cubes on 7-Scenes frames (or synth ones).
objscan_layer_benchmark(tsdf objscan::tsdf objscan::io objscan::synth)
# A 640x480 pair, synth or 7-Scenes, model from a TSDF raycast.
objscan_layer_benchmark(odometry objscan::odometry objscan::tsdf objscan::io objscan::synth)
# End-to-end reconstruct (frames/s, per-stage split) on a synth zip and on 7-Scenes.
objscan_layer_benchmark(pipeline objscan::pipeline objscan::eval objscan::synth objscan::io)
# FPFH, RANSAC, FGR, ICP on a pair written by bench/open3d_registration.py
# (OBJSCAN_REG_BENCH_DIR), else synth.
objscan_layer_benchmark(registration objscan::registration objscan::io objscan::synth)
# The g2o benchmark graphs and an Open3D fragment graph from ../shared/data.
objscan_layer_benchmark(posegraph objscan::posegraph)
# register_fragments / refine_registration on synth fragments and on Open3D's
# ICL-NUIM fragments (OBJSCAN_SCENE_BENCH_DIR, from bench/open3d_reconstruction.py).
objscan_layer_benchmark(scene objscan::scene objscan::synth objscan::io)
# The confusion table of the tracker's validation on labelled estimates (issue 19).
add_executable(calibrate_validation calibrate_validation.cpp)
target_link_libraries(calibrate_validation PRIVATE objscan::pipeline objscan::tracking objscan::io CLI11::CLI11
                                                   fmt::fmt nlohmann_json::nlohmann_json)
objscan_target_options(calibrate_validation)

# objscan record headless: encode + write + zip frames/s at PNG levels and encoder counts.
objscan_benchmark(bench_record SOURCES bench_record.cpp DEPS objscan::capture)
target_compile_definitions(bench_record PRIVATE OBJSCAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# objscan inspect's mesh stages (topology, ghosting, coverage, thumbnail) on a 720k-triangle mesh.
objscan_layer_benchmark(inspect objscan::inspect)
# dataset site of the 10,933-scan Redwood metadata (goal: < 10 s).
objscan_layer_benchmark(site objscan::site objscan::dataset)
# The 10-minute scan of issue 24: frames/s and resident memory over 18,000 frames.
add_executable(long_scan long_scan.cpp)
target_link_libraries(long_scan PRIVATE objscan::pipeline objscan::hifi objscan::io CLI11::CLI11 fmt::fmt)
objscan_target_options(long_scan)
