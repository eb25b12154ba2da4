# io: image codecs, frame sources (one reader per format), trajectories, PLY.
objscan_library(io
  SOURCES
    # frames: codecs, readers, Redwood writer
    png_codec.cpp jpeg_codec.cpp image_files.cpp depth.cpp intrinsics_io.cpp file_store.cpp
    sequence.cpp frame_source.cpp redwood_format.cpp redwood_reader.cpp redwood_writer.cpp
    tum_reader.cpp seven_scenes_reader.cpp open3d_reader.cpp scan_summary.cpp
    # recordings: RealSense .bag (ROS bag 2.0), ElasticFusion .klg, ScanNet .sens
    binary_file.cpp decompress.cpp raw_image.cpp rosbag.cpp ros_messages.cpp realsense_reader.cpp
    klg_reader.cpp sens_reader.cpp
    # geometry files
    ply.cpp ply_header.cpp ply_write.cpp trajectory_io.cpp
  PUBLIC_DEPS objscan::core
  PRIVATE_DEPS PkgConfig::SPNG JPEG::JPEG PkgConfig::LIBZIP nlohmann_json::nlohmann_json ZLIB::ZLIB
    BZip2::BZip2 PkgConfig::LZ4)

# .oni recordings and OpenNI2 cameras (oni_stream.h) through libopenni2 where
# it is found; without it those entry points say so (oni_stream_none.cpp).
pkg_check_modules(OPENNI2 IMPORTED_TARGET libopenni2)
if(OPENNI2_FOUND)
  target_sources(objscan_io PRIVATE oni_stream.cpp oni_reader.cpp)
  target_link_libraries(objscan_io PRIVATE PkgConfig::OPENNI2)
else()
  message(STATUS "OpenNI2 (libopenni2-dev) not found: objscan reads no .oni files and records from no camera")
  target_sources(objscan_io PRIVATE oni_stream_none.cpp oni_reader.cpp)
endif()
