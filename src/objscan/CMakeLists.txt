# One library per layer, bottom to top; an arrow only points down
# (docs/ARCHITECTURE.md draws them).
add_subdirectory(core)          # -> Eigen, TBB, fmt
add_subdirectory(io)            # -> core
add_subdirectory(synth)         # -> core
add_subdirectory(segment)       # -> io (handheld scans: background, masks, mode)
add_subdirectory(registration)  # -> core (nanoflann)
add_subdirectory(posegraph)     # -> core
add_subdirectory(scene)         # -> registration, posegraph
add_subdirectory(tsdf)          # -> core
add_subdirectory(eval)          # -> synth, io, tsdf, core
add_subdirectory(odometry)      # -> core
add_subdirectory(tracking)      # -> odometry, tsdf
add_subdirectory(pipeline)      # -> tracking, segment, io
add_subdirectory(hifi)          # -> pipeline, scene, tracking
add_subdirectory(dataset)       # -> io, segment (mode detection)
add_subdirectory(inspect)       # -> eval, io, registration
add_subdirectory(site)          # -> dataset, inspect, io (the dataset's web site)
add_subdirectory(commands)      # -> hifi, pipeline, eval, io (the CLI's and Python's commands)
add_subdirectory(capture)       # -> io, synth, tracking (dataset: catalog categories, child jobs)
