// A small, independent writer of OpenNI2 recordings (.oni), for tests that
// have no camera: it follows the ONI layout as OpenNI2's file driver
// (Source/Drivers/OniFile: DataRecords.h, PlayerNode.cpp, PlayerDevice.cpp)
// reads it, and shares no code with objscan's reader, which plays the file
// back through OpenNI2 itself (io/oni_stream.h).
//
// Layout written (little-endian, packed):
//   file header  "NI10", version 1.0.1.0 (64-bit positions), largest
//                timestamp (u64), largest node id (u32)
//   records      u32 magic "NIR\0", u32 type, u32 node id, u32 size of the
//                header + fields, u32 payload size, u64 undo position (0),
//                then the fields (strings as u32 length with the NUL, then
//                the bytes) and the payload:
//     NodeAdded (0x0D)   name, node type (2 depth, 3 image), codec ("NONE":
//                        uncompressed), frames, first and last timestamp,
//                        seek table position (0: none)
//     properties         general (0x06): xnMapOutputMode {x, y, fps}, xnFOV
//                        {h, v radians}, xnCropping (off); int (0x03):
//                        oniPixelFormat (100 depth mm, 200 RGB888)
//     NodeStateReady (0x09), NodeDataBegin (0x08: frames, last timestamp)
//     NewData (0x0A)     timestamp (us), frame number (from 1); the frame
//     End (0x0B)
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "objscan/core/camera.h"
#include "objscan/core/image.h"

namespace objscan::testing {

struct OniTestFrame {
  ImageU16 depth_mm;
  ImageRgb8 color;
  std::uint64_t timestamp_us = 0;
};

// Writes the frames (all of camera's size) as an uncompressed .oni whose
// fields of view give camera's focal lengths, depth before colour per frame.
void write_oni_test_file(const std::filesystem::path& file, const PinholeCamera& camera,
                         const std::vector<OniTestFrame>& frames);

}  // namespace objscan::testing
