// The ROS messages of a RealSense recording, deserialised (ROS 1 wire
// format: little-endian fields in order, strings and arrays as a uint32
// length and their bytes). Field orders follow the message definitions
// (sensor_msgs/Image, sensor_msgs/CameraInfo, geometry_msgs/Transform,
// std_msgs/Float32 and UInt32), with librealsense's addition: an Image whose
// header frame_id is "1" ends with a float32 depth_units (metres per unit).
// Every error names the message (`name`). Internal to io.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "objscan/core/image.h"
#include "objscan/core/se3.h"
#include "objscan/io/image_codec.h"

namespace objscan::io::detail {

struct RosImage {
  double stamp_s = 0.0;  // header.stamp
  std::uint32_t height = 0, width = 0;
  std::string encoding;  // "mono16", "16UC1", "rgb8", "bgr8", "rgba8", "bgra8", "mono8", ...
  bool big_endian = false;
  std::uint32_t step = 0;            // bytes per row
  ByteSpan data;                     // step * height bytes (a view into the message)
  std::optional<float> depth_units;  // librealsense: metres per depth unit
};
RosImage parse_ros_image(ByteSpan message, const std::string& name);

// A depth image message (mono16 / 16UC1) as raw uint16; other encodings are a FormatError.
void decode_ros_depth(ByteSpan message, ImageU16& out, const std::string& name);
// A colour image message (rgb8, bgr8, rgba8, bgra8, mono8) as RGB8.
void decode_ros_color(ByteSpan message, ImageRgb8& out, const std::string& name);

struct RosCameraInfo {
  std::uint32_t height = 0, width = 0;
  std::string distortion_model;
  std::vector<double> distortion;  // D
  std::array<double, 9> k{};       // row-major 3x3: fx 0 cx; 0 fy cy; 0 0 1
};
RosCameraInfo parse_ros_camera_info(ByteSpan message, const std::string& name);

float parse_ros_float32(ByteSpan message, const std::string& name);
std::uint32_t parse_ros_uint32(ByteSpan message, const std::string& name);
// geometry_msgs/Transform: translation (x, y, z), rotation quaternion (x, y, z, w).
Pose parse_ros_transform(ByteSpan message, const std::string& name);

}  // namespace objscan::io::detail
