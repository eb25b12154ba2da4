// OpenNI2 (Debian's libopenni2) as a source of colour + depth pairs: a .oni
// recording played back by OpenNI2's own file driver (OniFile: OpenNI2 opens
// the file as a device), or a camera (PrimeSense Carmine 1.08/1.09, Asus
// Xtion, Kinect v1 through OpenNI2's drivers). io's .oni reader (a
// FrameSource, frame_source.h) and capture's `oni:` and `openni2` devices are
// built on it. No OpenNI type appears here: without OpenNI2 at build time
// (openni_available() false) every function throws IoError saying so.
//
// Pairs: each depth frame goes with the colour frame nearest in time, within
// half a frame period (OpenNI's own depth-colour sync on a camera makes them
// agree). A depth frame without such a colour frame comes without colour
// (OniPair::has_color false): the caller counts or reports it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "objscan/core/camera.h"
#include "objscan/core/error.h"
#include "objscan/core/image.h"

namespace objscan::io {

// Whether objscan was built with OpenNI2.
bool openni_available();

// A camera OpenNI2 sees.
struct OniDeviceEntry {
  std::string uri;     // what open_camera() takes
  std::string name;    // "PS1080", "Kinect", ...
  std::string vendor;  // "PrimeSense", ...
};
// The cameras connected now (empty when none). Throws IoError if OpenNI2
// cannot start.
std::vector<OniDeviceEntry> list_openni_cameras();

struct OniStreamOptions {
  // Files: playback speed as OpenNI2 defines it: 1 the recorded rate, 2 twice
  // as fast, 0 as fast as OpenNI2 can (frames the reader is too slow for are
  // lost); negative: "manual", one frame per read, none lost (a reader).
  double playback_speed = -1.0;
  // Cameras: the video mode asked for, registration, sync and mirroring.
  int width = 640;
  int height = 480;
  int fps = 30;
  bool register_depth_to_color = true;  // the device maps depth into the colour camera
  bool frame_sync = true;               // depth and colour frames taken together
  bool mirror = false;                  // OpenNI's default is mirrored; scans are not
  // Throws InvalidArgument on a non-positive size or rate.
  void check() const {
    require(width > 0 && height > 0 && fps > 0, "OpenNI2 video mode {}x{} at {} Hz: all must be positive", width,
            height, fps);
  }
};

// What was opened.
struct OniStreamInfo {
  std::string uri;   // the file path or the camera's URI
  std::string name;  // device name ("oni file" for a recording)
  std::string vendor;
  std::string serial;  // the camera's serial number where it has one
  bool is_file = false;
  PinholeCamera camera;               // from the field of view of the stream depth is registered to
  std::string camera_origin;          // how the intrinsics were found
  bool color_registered = true;       // depth and colour pixels see the same point
  double fps = 30.0;                  // the depth stream's nominal rate
  std::optional<std::size_t> frames;  // files: depth frames in the recording
};

enum class OniRead {
  kOk,       // a pair (or a depth frame without colour) was read
  kTimeout,  // nothing came within the timeout (a camera that stalls)
  kEnd,      // files: the recording ended
};

struct OniPair {
  ImageRgb8 color;    // RGB, empty if has_color is false
  ImageU16 depth_mm;  // depth in millimetres, 0 = none
  bool has_color = false;
  std::int64_t frame = 0;         // the depth frame's number (OpenNI's frame index)
  std::int64_t timestamp_us = 0;  // the depth frame's device timestamp
};

class OniStream {
 public:
  // A camera: "" for the first one OpenNI2 finds, else its URI. Throws
  // IoError when none is connected (one line saying so, and how to use a
  // replay or synth device instead), or when it cannot give 16-bit depth in
  // mm and RGB colour at the asked mode.
  static std::unique_ptr<OniStream> open_camera(const std::string& uri, const OniStreamOptions& options = {});
  // A .oni recording through OpenNI2's file playback. Throws IoError if the
  // file is missing, FormatError naming it if OpenNI2 cannot play it or it
  // has no depth stream in mm and colour stream in RGB.
  static std::unique_ptr<OniStream> open_file(const std::filesystem::path& file, const OniStreamOptions& options = {});
  virtual ~OniStream() = default;

  virtual const OniStreamInfo& info() const = 0;
  // The next pair into `out` (buffers reused). timeout_ms bounds each wait
  // for a frame. FormatError naming the source for a frame of the wrong size
  // or format.
  virtual OniRead read(OniPair& out, int timeout_ms) = 0;
};

}  // namespace objscan::io
