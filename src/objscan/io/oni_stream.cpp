// OniStream through OpenNI2's C++ API (OpenNI.h of libopenni2-dev).
#include "objscan/io/oni_stream.h"

#include <cmath>
#include <cstring>
#include <mutex>

#include <OpenNI.h>

#include "objscan/core/error.h"

namespace objscan::io {

namespace {

namespace fs = std::filesystem;

constexpr const char* kNoCamera =
    "no OpenNI2 camera found (PrimeSense Carmine, Asus Xtion, Kinect v1): plug one in, or record without one "
    "from a scan (--device replay:SCAN) or a synthetic scene (--device synth:tabletop)";

// OpenNI2 is started once per process (it loads its drivers: PS1080 for
// PrimeSense cameras, OniFile for recordings) and left running.
void start_openni() {
  static std::once_flag once;
  static openni::Status status = openni::STATUS_OK;
  std::call_once(once, [] { status = openni::OpenNI::initialize(); });
  if (status != openni::STATUS_OK)
    throw IoError(fmt::format("OpenNI2 did not start: {}", openni::OpenNI::getExtendedError()));
}

std::string last_error() {
  std::string e = openni::OpenNI::getExtendedError();
  while (!e.empty() && (e.back() == '\n' || e.back() == ' ')) e.pop_back();
  return e.empty() ? std::string("no reason given") : e;
}

// Pinhole intrinsics from a stream's fields of view (radians), principal
// point at the image centre (pixel centres at integers: (w - 1) / 2).
PinholeCamera camera_from_fov(double hfov, double vfov, int width, int height) {
  PinholeCamera c;
  c.width = width;
  c.height = height;
  c.fx = 0.5 * width / std::tan(0.5 * hfov);
  c.fy = 0.5 * height / std::tan(0.5 * vfov);
  c.cx = 0.5 * (width - 1);
  c.cy = 0.5 * (height - 1);
  return c;
}

// A video mode of the sensor with this size, rate and pixel format, if any.
const openni::VideoMode* find_mode(const openni::SensorInfo* sensor, int w, int h, int fps,
                                   openni::PixelFormat format) {
  if (!sensor) return nullptr;
  const auto& modes = sensor->getSupportedVideoModes();
  for (int i = 0; i < modes.getSize(); ++i)
    if (modes[i].getResolutionX() == w && modes[i].getResolutionY() == h && modes[i].getFps() == fps &&
        modes[i].getPixelFormat() == format)
      return &modes[i];
  return nullptr;
}

class OpenNiStream final : public OniStream {
 public:
  OpenNiStream(const std::string& uri, bool is_file, const OniStreamOptions& options) : options_(options) {
    options_.check();
    start_openni();
    info_.is_file = is_file;
    const char* open_uri = uri.empty() ? openni::ANY_DEVICE : uri.c_str();
    if (device_.open(open_uri) != openni::STATUS_OK) {
      if (is_file) throw_for_file(uri, "OpenNI2 cannot play this file as a recording: {}", last_error());
      if (uri.empty()) throw IoError(kNoCamera);
      throw IoError(fmt::format("OpenNI2 camera {}: cannot open it: {}", uri, last_error()));
    }
    const openni::DeviceInfo& d = device_.getDeviceInfo();
    info_.uri = is_file ? uri : d.getUri();
    info_.name = is_file ? "oni file" : d.getName();
    info_.vendor = d.getVendor();
    if (!is_file) {
      char serial[128] = {};
      int size = sizeof(serial);
      if (device_.getProperty(ONI_DEVICE_PROPERTY_SERIAL_NUMBER, serial, &size) == openni::STATUS_OK)
        info_.serial.assign(serial, strnlen(serial, sizeof(serial)));
    }
    open_streams();
    describe();
  }

  ~OpenNiStream() override {
    // The frames first: OniFile's player thread may still be delivering to
    // the streams (a teardown race of libOniFile, OpenNI2 issue #51).
    dframe_.release();
    cframe_.release();
    depth_.stop();
    color_.stop();
    depth_.destroy();
    color_.destroy();
    device_.close();
  }

  const OniStreamInfo& info() const override { return info_; }

  OniRead read(OniPair& out, int timeout_ms) override {
    if (const OniRead r = next_depth(timeout_ms); r != OniRead::kOk) return r;
    copy_depth(dframe_, out.depth_mm);
    out.frame = dframe_.getFrameIndex();
    out.timestamp_us = static_cast<std::int64_t>(dframe_.getTimestamp());
    out.has_color = find_color(out.timestamp_us, timeout_ms);
    if (out.has_color) {
      out.color = latest_color_;
      have_color_ = false;  // each colour frame pairs once
    } else {
      out.color.resize(0, 0);
    }
    return OniRead::kOk;
  }

 private:
  void open_streams() {
    if (!device_.hasSensor(openni::SENSOR_DEPTH) || !device_.hasSensor(openni::SENSOR_COLOR))
      fail("needs a depth and a colour stream (this one has {}{})",
           device_.hasSensor(openni::SENSOR_DEPTH) ? "depth" : "no depth",
           device_.hasSensor(openni::SENSOR_COLOR) ? ", colour" : ", no colour");
    if (depth_.create(device_, openni::SENSOR_DEPTH) != openni::STATUS_OK ||
        color_.create(device_, openni::SENSOR_COLOR) != openni::STATUS_OK)
      fail("cannot create its streams: {}", last_error());
    if (info_.is_file) {
      openni::PlaybackControl* playback = device_.getPlaybackControl();
      if (!playback) fail("OpenNI2 gives no playback control for it");
      // Repeat on: with it off, libOniFile's player thread, left at the end
      // of the file, crashed now and then as the device closed (about 1 run
      // in 20 on a loaded machine; 0 in 160 with it on). The end is told by
      // the frame counts and by a frame number going back (a wrap).
      playback->setRepeatEnabled(true);
      playback->setSpeed(static_cast<float>(options_.playback_speed < 0 ? -1.0 : options_.playback_speed));
      info_.frames = static_cast<std::size_t>(std::max(0, playback->getNumberOfFrames(depth_)));
      depth_total_ = playback->getNumberOfFrames(depth_);
      color_total_ = playback->getNumberOfFrames(color_);
    } else {
      set_camera_modes();
    }
    if (depth_.start() != openni::STATUS_OK || color_.start() != openni::STATUS_OK)
      fail("cannot start its streams: {}", last_error());
  }

  void set_camera_modes() {
    const int w = options_.width, h = options_.height, fps = options_.fps;
    const openni::VideoMode* dm =
        find_mode(device_.getSensorInfo(openni::SENSOR_DEPTH), w, h, fps, openni::PIXEL_FORMAT_DEPTH_1_MM);
    const openni::VideoMode* cm =
        find_mode(device_.getSensorInfo(openni::SENSOR_COLOR), w, h, fps, openni::PIXEL_FORMAT_RGB888);
    if (!dm || !cm) fail("has no {}x{} at {} Hz mode with depth in mm and RGB colour", w, h, fps);
    if (depth_.setVideoMode(*dm) != openni::STATUS_OK || color_.setVideoMode(*cm) != openni::STATUS_OK)
      fail("cannot set {}x{} at {} Hz: {}", w, h, fps, last_error());
    depth_.setMirroringEnabled(options_.mirror);
    color_.setMirroringEnabled(options_.mirror);
    if (options_.register_depth_to_color &&
        device_.isImageRegistrationModeSupported(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR))
      device_.setImageRegistrationMode(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR);
    if (options_.frame_sync) device_.setDepthColorSyncEnabled(true);
  }

  void describe() {
    const openni::VideoMode dm = depth_.getVideoMode();
    const openni::VideoMode cm = color_.getVideoMode();
    if (dm.getPixelFormat() != openni::PIXEL_FORMAT_DEPTH_1_MM &&
        dm.getPixelFormat() != openni::PIXEL_FORMAT_DEPTH_100_UM)
      fail("its depth stream is not in mm or 100 um (OpenNI pixel format {})", static_cast<int>(dm.getPixelFormat()));
    if (cm.getPixelFormat() != openni::PIXEL_FORMAT_RGB888)
      fail("its colour stream is not RGB888 (OpenNI pixel format {})", static_cast<int>(cm.getPixelFormat()));
    if (dm.getResolutionX() != cm.getResolutionX() || dm.getResolutionY() != cm.getResolutionY())
      fail("depth {}x{} and colour {}x{} differ in size", dm.getResolutionX(), dm.getResolutionY(), cm.getResolutionX(),
           cm.getResolutionY());
    info_.fps = dm.getFps() > 0 ? dm.getFps() : 30.0;
    // Registered depth is seen from the colour camera.
    const openni::ImageRegistrationMode reg = device_.getImageRegistrationMode();
    const bool registered = reg == openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR;
    // A recording does not say whether registration was on; OpenNI's
    // recorder keeps the mode of the device, read back as the playback
    // device's mode. Where it says nothing, colour is taken as registered.
    info_.color_registered = registered || info_.is_file;
    const openni::VideoStream& view = registered ? color_ : depth_;
    info_.camera = camera_from_fov(view.getHorizontalFieldOfView(), view.getVerticalFieldOfView(), dm.getResolutionX(),
                                   dm.getResolutionY());
    info_.camera_origin = fmt::format("OpenNI2 field of view of the {} stream", registered ? "colour" : "depth");
    if (!(info_.camera.fx > 0 && info_.camera.fy > 0 && std::isfinite(info_.camera.fx) &&
          std::isfinite(info_.camera.fy)))
      fail("gives no usable field of view ({} x {} rad)", view.getHorizontalFieldOfView(),
           view.getVerticalFieldOfView());
    depth_scale_ = dm.getPixelFormat() == openni::PIXEL_FORMAT_DEPTH_100_UM ? 10 : 1;
  }

  template <typename... Args>
  [[noreturn]] void fail(fmt::format_string<Args...> what, Args&&... args) const {
    const std::string where = info_.is_file ? info_.uri : "OpenNI2 camera " + device_name();
    const std::string message = fmt::format(what, std::forward<Args>(args)...);
    if (info_.is_file) throw_for_file(where, "{}", message);
    throw IoError(where + ": " + message);
  }
  std::string device_name() const { return info_.name.empty() ? info_.uri : info_.name; }

  bool file_done(int index, int total) const { return info_.is_file && total >= 0 && index >= total; }

  // Waits for the next depth frame into dframe_; colour frames that come
  // first become latest_color_.
  OniRead next_depth(int timeout_ms) {
    if (file_done(depth_index_, depth_total_)) return OniRead::kEnd;
    openni::VideoStream* streams[2] = {&depth_, &color_};
    for (;;) {
      int ready = -1;
      const int n = file_done(color_index_, color_total_) ? 1 : 2;
      const openni::Status s = openni::OpenNI::waitForAnyStream(streams, n, &ready, timeout_ms);
      // A file whose frames stop before its count ends there (a recording
      // cut short); a camera may only stall.
      if (s != openni::STATUS_OK) return info_.is_file ? OniRead::kEnd : OniRead::kTimeout;
      if (ready == 1) {
        read_color();
        continue;
      }
      if (depth_.readFrame(&dframe_) != openni::STATUS_OK) fail("cannot read a depth frame: {}", last_error());
      if (info_.is_file && dframe_.getFrameIndex() <= depth_index_) {  // the player wrapped: the file ended
        depth_total_ = depth_index_;
        return OniRead::kEnd;
      }
      depth_index_ = dframe_.getFrameIndex();
      return OniRead::kOk;
    }
  }

  // False when a file's colour wrapped to its start (its colour ended).
  bool read_color() {
    if (color_.readFrame(&cframe_) != openni::STATUS_OK) fail("cannot read a colour frame: {}", last_error());
    if (info_.is_file && cframe_.getFrameIndex() <= color_index_) {
      color_total_ = color_index_;
      return false;
    }
    color_index_ = cframe_.getFrameIndex();
    copy_color(cframe_, latest_color_);
    latest_color_us_ = static_cast<std::int64_t>(cframe_.getTimestamp());
    have_color_ = true;
    return true;
  }

  // Pairs the depth frame taken at depth_us with the colour frame nearest
  // in time, reading colour frames until one is not older than it.
  bool find_color(std::int64_t depth_us, int timeout_ms) {
    const auto tolerance_us = static_cast<std::int64_t>(0.5e6 / info_.fps);
    openni::VideoStream* streams[1] = {&color_};
    while (!have_color_ || latest_color_us_ < depth_us - tolerance_us) {
      if (file_done(color_index_, color_total_)) break;
      int ready = -1;
      if (openni::OpenNI::waitForAnyStream(streams, 1, &ready, timeout_ms) != openni::STATUS_OK) break;
      if (!read_color()) break;
    }
    return have_color_ && std::llabs(latest_color_us_ - depth_us) <= tolerance_us;
  }

  void copy_depth(const openni::VideoFrameRef& f, ImageU16& out) const {
    check_size(f, "depth");
    out.resize(f.getWidth(), f.getHeight());
    const auto* base = static_cast<const std::uint8_t*>(f.getData());
    for (int y = 0; y < f.getHeight(); ++y) {
      const auto* row =
          reinterpret_cast<const std::uint16_t*>(base + static_cast<std::size_t>(y) * f.getStrideInBytes());
      std::uint16_t* dst = out.row(y);
      if (depth_scale_ == 1)
        std::memcpy(dst, row, sizeof(std::uint16_t) * static_cast<std::size_t>(f.getWidth()));
      else
        for (int x = 0; x < f.getWidth(); ++x) dst[x] = static_cast<std::uint16_t>((row[x] + 5) / 10);
    }
  }

  void copy_color(const openni::VideoFrameRef& f, ImageRgb8& out) const {
    check_size(f, "colour");
    out.resize(f.getWidth(), f.getHeight());
    const auto* base = static_cast<const std::uint8_t*>(f.getData());
    for (int y = 0; y < f.getHeight(); ++y)
      std::memcpy(out.row(y), base + static_cast<std::size_t>(y) * f.getStrideInBytes(),
                  3 * static_cast<std::size_t>(f.getWidth()));
  }

  void check_size(const openni::VideoFrameRef& f, const char* what) const {
    const int bytes = std::strcmp(what, "depth") == 0 ? 2 : 3;
    if (f.getWidth() != info_.camera.width || f.getHeight() != info_.camera.height ||
        f.getStrideInBytes() < bytes * f.getWidth() ||
        f.getDataSize() < f.getStrideInBytes() * (f.getHeight() - 1) + bytes * f.getWidth())
      fail("{} frame {} is {}x{} ({} bytes, stride {}), expected {}x{}", what, f.getFrameIndex(), f.getWidth(),
           f.getHeight(), f.getDataSize(), f.getStrideInBytes(), info_.camera.width, info_.camera.height);
  }

  OniStreamOptions options_;
  OniStreamInfo info_;
  openni::Device device_;
  openni::VideoStream depth_, color_;
  openni::VideoFrameRef dframe_, cframe_;
  int depth_scale_ = 1;                      // raw units per mm (10 for 100 um)
  int depth_total_ = -1, color_total_ = -1;  // files: frames per stream
  int depth_index_ = 0, color_index_ = 0;    // the last frame read of each
  ImageRgb8 latest_color_;                   // the newest colour frame not paired yet
  std::int64_t latest_color_us_ = 0;
  bool have_color_ = false;
};

}  // namespace

bool openni_available() { return true; }

std::vector<OniDeviceEntry> list_openni_cameras() {
  start_openni();
  openni::Array<openni::DeviceInfo> devices;
  openni::OpenNI::enumerateDevices(&devices);
  std::vector<OniDeviceEntry> out;
  for (int i = 0; i < devices.getSize(); ++i)
    out.push_back({devices[i].getUri(), devices[i].getName(), devices[i].getVendor()});
  return out;
}

std::unique_ptr<OniStream> OniStream::open_camera(const std::string& uri, const OniStreamOptions& options) {
  return std::make_unique<OpenNiStream>(uri, false, options);
}

std::unique_ptr<OniStream> OniStream::open_file(const fs::path& file, const OniStreamOptions& options) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw_for_file<IoError>(file.string(), "no such file");
  return std::make_unique<OpenNiStream>(file.string(), true, options);
}

}  // namespace objscan::io
