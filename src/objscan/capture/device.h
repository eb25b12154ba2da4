// Devices: one interface over every source `objscan record` records from,
// each delivering time-stamped colour + depth pairs with the device's frame
// numbers (capture/frame.h). A device is named by a spec:
//
//   openni2[:URI]   a camera through OpenNI2 (PrimeSense Carmine 1.08/1.09,
//                   the paper's, Asus Xtion, Kinect v1): 640x480 at 30 Hz,
//                   depth registered to colour by the device, frame sync on,
//                   mirroring off, device timestamps kept (io/oni_stream.h)
//   oni:FILE        a .oni recording played by OpenNI2 itself at its
//                   recorded rate (times rate)
//   replay:SCAN     any scan objscan reads (io::open_frame_source), at its
//                   recorded rate times `rate`; rate 0 is lock-step: a frame
//                   whenever one is asked for (tests); frame numbers and
//                   timestamps are the scan's (a scan without capture times
//                   is given frame / 30 s)
//   synth:SCENE[,key=value...]  the synthetic renderer as a live camera, as
//                   `objscan synth` renders it: keys path (default: the
//                   scene's own), frames (of one loop, 300), noise (carmine,
//                   none), seed (1), speed (1); frame i is the path's frame
//                   i mod frames, at i / 30 s, so it plays for ever (the
//                   orbit closes on itself)
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "objscan/capture/frame.h"
#include "objscan/core/camera.h"

namespace objscan::capture {

// What a device is; the recording's sidecar keeps it.
struct DeviceInfo {
  std::string spec;              // as opened: "synth:tabletop", "replay:scan.zip", "openni2", "oni:x.oni"
  std::string kind;              // "synth", "replay", "openni2", "oni"
  std::string name;              // for people: "PrimeSense PS1080", "replay of scan.zip", ...
  std::string serial;            // the camera's serial number, else empty
  PinholeCamera camera;          // intrinsics of the depth image (and of colour, where registered)
  std::string camera_origin;     // where the intrinsics came from
  bool color_registered = true;  // colour pixel (u, v) sees the point of depth pixel (u, v)
  double fps = 30.0;             // the nominal frame rate
  bool lock_step = false;        // frames come as fast as they are read: a consumer may wait (tests)
};

enum class ReadStatus {
  kOk,       // a frame was read
  kTimeout,  // none came in time (a live camera that stalls)
  kEnd,      // the device has no more frames (a replay or file that ended)
};

class Device {
 public:
  virtual ~Device() = default;
  virtual const DeviceInfo& info() const = 0;
  // Waits for the next frame, at most timeout_ms, into `out` (buffers
  // reused). Throws IoError / FormatError when the device fails.
  virtual ReadStatus read(CapturedFrame& out, int timeout_ms) = 0;
};

struct DeviceOptions {
  // replay, oni, synth: speed as a multiple of the recorded rate (1 = real
  // time, 2 = twice as fast); 0 = lock-step (replay, synth: a frame whenever
  // one is read, no waiting). Cameras ignore it.
  double rate = 1.0;
  // replay: start again at the end, frame numbers and timestamps going on
  // (for long runs from a short scan); synth loops anyway.
  bool loop = false;
  // Throws InvalidArgument for a negative or non-finite rate.
  void check() const;
};

// Opens the device a spec names (see above). Throws InvalidArgument for an
// unknown or malformed spec (listing the kinds), IoError when the device is
// missing (no camera: one line saying so, and how to use replay: or synth:),
// FormatError for a scan that cannot be read.
std::unique_ptr<Device> open_device(const std::string& spec, const DeviceOptions& options = {});

struct DeviceListEntry {
  std::string spec;         // what to pass to --device
  std::string description;  // what it is
};
// The OpenNI2 cameras connected now, then the virtual devices (oni:FILE,
// replay:SCAN, synth:SCENE) with what they need. Never throws: a camera
// layer that cannot start is reported in its entry.
std::vector<DeviceListEntry> list_devices();

namespace detail {
std::unique_ptr<Device> open_replay(const std::string& scan, const DeviceOptions& options);
std::unique_ptr<Device> open_synth(const std::string& scene_and_keys, const DeviceOptions& options);
std::unique_ptr<Device> open_openni_camera(const std::string& uri);
std::unique_ptr<Device> open_oni_file(const std::string& file, const DeviceOptions& options);
}  // namespace detail

}  // namespace objscan::capture
