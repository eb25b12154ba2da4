# capture: devices (OpenNI2 cameras and .oni files through io, replay of any
# scan, the synthetic renderer), the crash-safe recorder, recovery, the live
# view's colour code, live tracking feedback, the recordings mode and its
# jobs: everything `objscan record` does, without a window.
find_package(Threads REQUIRED)
objscan_library(capture
  SOURCES
    # devices
    frame.cpp device.cpp replay_device.cpp synth_device.cpp openni_device.cpp
    # the recorder and its files
    disk.cpp sidecar.cpp recording_folder.cpp recorder.cpp recovery.cpp
    # what the app shows and does
    live_view.cpp live_tracker.cpp session.cpp recordings.cpp jobs.cpp ui_script.cpp thread_stats.cpp
  PUBLIC_DEPS objscan::io objscan::synth objscan::tracking
  PRIVATE_DEPS objscan::dataset TBB::tbb nlohmann_json::nlohmann_json Threads::Threads)
