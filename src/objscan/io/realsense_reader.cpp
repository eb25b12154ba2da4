// RealSense recordings (.bag, librealsense's "RS2 file format" on ROS bag
// 2.0; src/media/ros/ros_file_format.h of librealsense names the topics):
//   /file_version                                   std_msgs/UInt32 (2, 3, ...)
//   /device_D/sensor_S/Depth_N/image/data           sensor_msgs/Image, mono16 (Z16)
//   /device_D/sensor_S/Color_N/image/data           sensor_msgs/Image, rgb8 / bgr8 / ...
//   <stream>/info/camera_info                        sensor_msgs/CameraInfo (K, size)
//   <stream>/tf/G                                    geometry_msgs/Transform: extrinsics
//                                                    from group G's reference stream
//                                                    to this stream (p_s = R p_ref + t)
//   /device_D/sensor_S/option/Depth Units/value      std_msgs/Float32, metres per unit
// An Image whose header frame_id is "1" also carries its own depth units
// (ros_messages.h); those win. The first Depth and the first Color stream are
// read; frame k is the k-th depth message, its time the record time, its
// colour the colour message nearest in time (TUM's associate rule,
// tum_max_difference_s). Colour is a second camera: it is scaled to the
// depth size and described by color_camera() unless it has the depth's
// intrinsics, size and position.
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <regex>
#include <tuple>

#include <fmt/format.h>

#include "objscan/core/error.h"
#include "objscan/io/readers.h"
#include "objscan/io/ros_messages.h"
#include "objscan/io/rosbag.h"

namespace objscan::io::detail {

namespace fs = std::filesystem;

namespace {

// Hands out bag messages by name ("<topic>@<time>s").
class BagStore final : public FileStore {
 public:
  explicit BagStore(std::shared_ptr<RosBag> bag) : bag_(std::move(bag)), prefix_(bag_->name() + ":") {}
  std::string add(const BagMessage& m) {
    std::string name = bag_->describe(m).substr(prefix_.size());
    messages_[name] = m;
    return name;
  }
  void read(const std::string& name, Bytes& out) override {
    const auto it = messages_.find(name);
    if (it == messages_.end()) throw_for_file<IoError>(describe(name), "no such message in the bag");
    bag_->read_message(it->second, out);
  }
  const std::string& prefix() const override { return prefix_; }

 private:
  std::shared_ptr<RosBag> bag_;
  std::string prefix_;
  std::map<std::string, BagMessage> messages_;
};

struct Stream {
  std::string prefix;  // "/device_0/sensor_0/Depth_0"
  std::string sensor;  // "/device_0/sensor_0"
  std::uint32_t connection = 0;
};

// The first stream of `kind` ("Depth", "Color") with image data, by device, sensor and stream number.
std::optional<Stream> find_stream(const RosBag& bag, const std::string& kind) {
  const std::regex re("^(/device_(\\d+)/sensor_(\\d+))/" + kind + "_(\\d+)/image/data$");
  std::optional<std::tuple<long, long, long>> best;
  std::optional<Stream> found;
  for (const BagConnection& c : bag.connections()) {
    std::smatch m;
    if (c.type != "sensor_msgs/Image" || !std::regex_match(c.topic, m, re)) continue;
    const std::tuple<long, long, long> key{std::stol(m[2]), std::stol(m[3]), std::stol(m[4])};
    if (best && *best <= key) continue;
    best = key;
    found = Stream{c.topic.substr(0, c.topic.size() - std::string("/image/data").size()), m[1], c.id};
  }
  return found;
}

// The first message of `topic` (of ROS type `type`), if the bag has one.
std::optional<Bytes> first_message(RosBag& bag, const std::string& topic, const std::string& type,
                                   std::string* name = nullptr) {
  for (const BagConnection& c : bag.connections()) {
    if (c.topic != topic) continue;
    if (c.type != type) throw_for_file(bag.name(), "topic {} is a {}, expected {}", topic, c.type, type);
    const auto messages = bag.messages(c.id);
    if (messages.empty()) continue;
    Bytes out;
    bag.read_message(messages.front(), out);
    if (name) *name = bag.describe(messages.front());
    return out;
  }
  return std::nullopt;
}

// A stream's extrinsics from its group's reference stream (<stream>/tf/G), or identity.
Pose stream_extrinsics(RosBag& bag, const Stream& s) {
  for (const BagConnection& c : bag.connections())
    if (c.topic.starts_with(s.prefix + "/tf/") && c.type == "geometry_msgs/Transform") {
      std::string name;
      if (auto msg = first_message(bag, c.topic, c.type, &name)) return parse_ros_transform(*msg, name);
    }
  return Pose::Identity();
}

RosCameraInfo camera_info(RosBag& bag, const Stream& s) {
  const std::string topic = s.prefix + "/info/camera_info";
  std::string name;
  const auto msg = first_message(bag, topic, "sensor_msgs/CameraInfo", &name);
  if (!msg) throw_for_file(bag.name(), "no intrinsics for {} (topic {} is missing)", s.prefix, topic);
  RosCameraInfo info = parse_ros_camera_info(*msg, name);
  if (!(info.k[0] > 0) || !(info.k[4] > 0))
    throw_for_file(name, "focal lengths {}, {} are not positive", info.k[0], info.k[4]);
  if (info.width == 0 || info.height == 0) throw_for_file(name, "image size {}x{}", info.width, info.height);
  return info;
}

// Metres per unit as the recorder meant them: a float32's shortest decimal
// (0.001, not 0.0010000000475), so that 1 / units is 1000.
double units_value(float units) { return std::stod(fmt::format("{}", units)); }

// Raw depth units per metre: the first depth image's own units, else the
// depth sensor's Depth Units option, else the override.
std::optional<double> depth_scale(RosBag& bag, const Stream& depth, const RosImage& first) {
  if (first.depth_units && *first.depth_units > 0) return 1.0 / units_value(*first.depth_units);
  const std::string topic = depth.sensor + "/option/Depth Units/value";
  std::string name;
  if (const auto msg = first_message(bag, topic, "std_msgs/Float32", &name)) {
    const float units = parse_ros_float32(*msg, name);
    if (!(units > 0) || !std::isfinite(units)) throw_for_file(name, "depth units {} m are not positive", units);
    return 1.0 / units_value(units);
  }
  return std::nullopt;
}

void check_file_version(RosBag& bag) {
  std::string name;
  if (const auto msg = first_message(bag, "/file_version", "std_msgs/UInt32", &name)) {
    const std::uint32_t v = parse_ros_uint32(*msg, name);
    if (v < 2) throw_for_file(bag.name(), "RealSense file format version {}: objscan reads version 2 and later", v);
  }
}

void add_frames(Sequence& seq, RosBag& bag, BagStore& store, const Stream& depth, const Stream& color,
                double max_difference_s) {
  const std::vector<BagMessage> d = bag.messages(depth.connection), c = bag.messages(color.connection);
  std::vector<double> td, tc;
  for (const BagMessage& m : d) td.push_back(m.time_s);
  for (const BagMessage& m : c) tc.push_back(m.time_s);
  std::vector<std::int64_t> color_of(d.size(), -1);
  for (const auto& [i, j] : associate_timestamps(td, tc, max_difference_s)) color_of[i] = static_cast<std::int64_t>(j);
  for (std::size_t i = 0; i < d.size(); ++i) {
    FrameEntry e;
    e.index = static_cast<std::int64_t>(i);
    e.timestamp_s = d[i].time_s;
    e.depth = store.add(d[i]);
    if (color_of[i] >= 0) e.color = store.add(c[static_cast<std::size_t>(color_of[i])]);
    seq.frames.push_back(std::move(e));
  }
}

// Colour as a second camera, unless it is the depth camera.
void set_color_camera(Sequence& seq, const RosCameraInfo& ci, const ImageSize& depth_size, const Pose& depth_ext,
                      const Pose& color_ext) {
  const Pose depth_to_color = color_ext * depth_ext.inverse();
  NativeColorCamera n{ci.k[0],
                      ci.k[4],
                      ci.k[2],
                      ci.k[5],
                      {static_cast<int>(ci.width), static_cast<int>(ci.height)},
                      depth_to_color.translation()};
  const PinholeCamera& d = seq.camera;
  const bool same = n.size.width == depth_size.width && n.size.height == depth_size.height && n.fx == d.fx &&
                    n.fy == d.fy && n.cx == d.cx && n.cy == d.cy && n.depth_to_color_m.norm() < 1e-6;
  if (same) return;
  seq.native_color_camera = n;
  seq.color_registered = false;
}

}  // namespace

bool is_rosbag_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  char head[9] = {};
  return in.read(head, 9) && std::memcmp(head, "#ROSBAG V", 9) == 0;
}

Sequence read_realsense_bag(const fs::path& path, const SourceOptions& options) {
  auto bag = std::make_shared<RosBag>(path);
  check_file_version(*bag);
  const auto depth = find_stream(*bag, "Depth");
  if (!depth)
    throw_for_file(path.string(),
                   "no depth stream (a /device_N/sensor_N/Depth_N/image/data topic): not a "
                   "RealSense recording with depth");
  const auto color = find_stream(*bag, "Color");
  if (!color)
    throw_for_file(path.string(),
                   "no colour stream (a /device_N/sensor_N/Color_N/image/data topic): record "
                   "the Color stream with the Depth stream");
  Sequence seq;
  seq.format_name = "realsense-bag";
  seq.path = path;
  auto store = std::make_unique<BagStore>(bag);
  add_frames(seq, *bag, *store, *depth, *color, options.tum_max_difference_s);
  if (seq.frames.empty()) throw_for_file(path.string(), "the depth stream {} has no frames", depth->prefix);
  Bytes first;
  store->read(seq.frames.front().depth, first);
  const RosImage first_depth = parse_ros_image(first, store->describe(seq.frames.front().depth));
  const ImageSize size{static_cast<int>(first_depth.width), static_cast<int>(first_depth.height)};
  seq.depth_size = size;
  seq.depth_codec = DepthCodec::kRosImage;
  seq.color_codec = ColorCodec::kRosImage;
  seq.has_timestamps = true;
  const RosCameraInfo dci = camera_info(*bag, *depth);
  if (dci.width != first_depth.width || dci.height != first_depth.height)
    throw_for_file(path.string(), "{}/info/camera_info is for {}x{} images, its depth images are {}x{}", depth->prefix,
                   dci.width, dci.height, size.width, size.height);
  seq.camera = PinholeCamera{dci.k[0], dci.k[4], dci.k[2], dci.k[5], size.width, size.height};
  seq.camera_has_size = true;
  seq.camera_origin = path.string() + ":" + depth->prefix + "/info/camera_info";
  if (const auto scale = depth_scale(*bag, *depth, first_depth))
    seq.depth.depth_scale_per_m = *scale;
  else if (!options.depth_scale_per_m)
    throw_for_file(path.string(),
                   "no depth units: neither the depth images nor {}/option/Depth Units/value say "
                   "them (give the depth scale)",
                   depth->sensor);
  set_color_camera(seq, camera_info(*bag, *color), size, stream_extrinsics(*bag, *depth),
                   stream_extrinsics(*bag, *color));
  seq.store = std::move(store);
  return seq;
}

}  // namespace objscan::io::detail
