#include "objscan/io/ros_messages.h"

#include <cmath>
#include <cstring>

#include "objscan/core/error.h"
#include "objscan/io/binary_file.h"

namespace objscan::io::detail {

namespace {

// std_msgs/Header: seq, stamp (sec, nsec), frame_id. Returns the stamp.
double read_header(ByteReader& r, std::string& frame_id) {
  r.read<std::uint32_t>();
  const auto sec = r.read<std::uint32_t>();
  const auto nsec = r.read<std::uint32_t>();
  frame_id = r.ros_string("header.frame_id");
  return sec + 1e-9 * nsec;
}

void expect_end(const ByteReader& r, const char* type) {
  if (r.remaining() != 0) throw_for_file(r.name(), "{} bytes after the end of the {} message", r.remaining(), type);
}

int channels_of(const std::string& encoding) {
  if (encoding == "rgb8" || encoding == "bgr8") return 3;
  if (encoding == "rgba8" || encoding == "bgra8") return 4;
  if (encoding == "mono8" || encoding == "8UC1") return 1;
  return 0;
}

}  // namespace

RosImage parse_ros_image(ByteSpan message, const std::string& name) {
  ByteReader r(message, name);
  RosImage img;
  std::string frame_id;
  img.stamp_s = read_header(r, frame_id);
  img.height = r.read<std::uint32_t>();
  img.width = r.read<std::uint32_t>();
  img.encoding = r.ros_string("encoding");
  img.big_endian = r.read<std::uint8_t>() != 0;
  img.step = r.read<std::uint32_t>();
  const auto size = r.read<std::uint32_t>();
  img.data = r.take(size, "the image data");
  if (frame_id == "1" && r.remaining() == 4) img.depth_units = r.read<float>();
  expect_end(r, "sensor_msgs/Image");
  if (static_cast<std::uint64_t>(img.step) * img.height != size)
    throw_for_file(name, "image data has {} bytes, {} rows of {} bytes need {}", size, img.height, img.step,
                   static_cast<std::uint64_t>(img.step) * img.height);
  if (img.width == 0 || img.height == 0 || img.width > 1u << 15 || img.height > 1u << 15)
    throw_for_file(name, "image size {}x{} is not usable", img.width, img.height);
  return img;
}

void decode_ros_depth(ByteSpan message, ImageU16& out, const std::string& name) {
  const RosImage img = parse_ros_image(message, name);
  if (img.encoding != "mono16" && img.encoding != "16UC1")
    throw_for_file(name, "depth image encoding \"{}\": expected mono16 or 16UC1", img.encoding);
  if (img.step < img.width * 2) throw_for_file(name, "row step {} is less than 2 x width {}", img.step, img.width);
  const int w = static_cast<int>(img.width), h = static_cast<int>(img.height);
  out.resize(w, h);
  for (int y = 0; y < h; ++y) {
    std::uint16_t* row = out.row(y);
    std::memcpy(row, img.data.data() + static_cast<std::size_t>(y) * img.step, static_cast<std::size_t>(w) * 2);
    if (img.big_endian)
      for (int x = 0; x < w; ++x) row[x] = static_cast<std::uint16_t>((row[x] >> 8) | (row[x] << 8));
  }
}

void decode_ros_color(ByteSpan message, ImageRgb8& out, const std::string& name) {
  const RosImage img = parse_ros_image(message, name);
  const int c = channels_of(img.encoding);
  if (c == 0)
    throw_for_file(name, "colour image encoding \"{}\" is not supported (rgb8, bgr8, rgba8, bgra8, mono8)",
                   img.encoding);
  if (img.step < img.width * static_cast<std::uint32_t>(c))
    throw_for_file(name, "row step {} is less than {} x width {}", img.step, c, img.width);
  const bool bgr = img.encoding[0] == 'b';
  const int w = static_cast<int>(img.width), h = static_cast<int>(img.height);
  out.resize(w, h);
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* in = img.data.data() + static_cast<std::size_t>(y) * img.step;
    Rgb8* row = out.row(y);
    for (int x = 0; x < w; ++x, in += c) {
      if (c == 1)
        row[x] = {in[0], in[0], in[0]};
      else if (bgr)
        row[x] = {in[2], in[1], in[0]};
      else
        row[x] = {in[0], in[1], in[2]};
    }
  }
}

RosCameraInfo parse_ros_camera_info(ByteSpan message, const std::string& name) {
  ByteReader r(message, name);
  RosCameraInfo info;
  std::string frame_id;
  read_header(r, frame_id);
  info.height = r.read<std::uint32_t>();
  info.width = r.read<std::uint32_t>();
  info.distortion_model = r.ros_string("distortion_model");
  const auto n = r.read<std::uint32_t>();
  if (n > 64) throw_for_file(name, "{} distortion coefficients", n);
  for (std::uint32_t i = 0; i < n; ++i) info.distortion.push_back(r.read<double>());
  for (double& k : info.k) k = r.read<double>();
  // R, P, binning and roi follow; objscan needs none of them.
  return info;
}

float parse_ros_float32(ByteSpan message, const std::string& name) {
  ByteReader r(message, name);
  const float v = r.read<float>();
  expect_end(r, "std_msgs/Float32");
  return v;
}

std::uint32_t parse_ros_uint32(ByteSpan message, const std::string& name) {
  ByteReader r(message, name);
  const auto v = r.read<std::uint32_t>();
  expect_end(r, "std_msgs/UInt32");
  return v;
}

Pose parse_ros_transform(ByteSpan message, const std::string& name) {
  ByteReader r(message, name);
  double v[7];
  for (double& x : v) x = r.read<double>();
  expect_end(r, "geometry_msgs/Transform");
  const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
  if (!std::isfinite(q.norm()) || std::abs(q.norm() - 1.0) > 1e-3)
    throw_for_file(name, "rotation quaternion has norm {}, expected 1", q.norm());
  Pose p = Pose::Identity();
  p.linear() = q.normalized().toRotationMatrix();
  p.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return p;
}

}  // namespace objscan::io::detail
