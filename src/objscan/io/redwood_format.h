// The Redwood object-scan layout (redwood-3dscan readme, "File Format"): a
// zip per scan with rgb/<frame>-<timestamp_us>.jpg (colour) and
// depth/<frame>-<timestamp_us>.png (16-bit, mm), e.g.
// rgb/0000001-000000000000.jpg: 7-digit frame numbers, 12-digit timestamps
// in microseconds. The same layout as a plain folder reads too.
//
// Sidecars (objscan's, not the dataset's; the zip stays the dataset's own
// format): next to scan "dir/00033.zip" (or folder "dir/00033"),
//   dir/00033.intrinsic.json  intrinsics when not the PrimeSense default
//                             (Open3D PinholeCameraIntrinsic JSON),
//   dir/00033.gt.log          ground-truth world_from_camera per frame, Redwood
//                             .log format, pose id = frame number,
//   dir/00033.recording.json  what `objscan record` knew of the recording
//                             (capture/sidecar.h); the reader takes its
//                             "color_registered" (false: raw colour of a
//                             second camera, e.g. a replayed Kinect v1 scan).
// RedwoodWriter writes the first two; the Redwood reader reads all three
// when present.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace objscan::io {

struct RedwoodName {
  std::int64_t frame = 0;         // frame number
  std::int64_t timestamp_us = 0;  // capture time, microseconds
};

// Parses "<digits>-<digits>.<jpg|jpeg|png>"; nullopt for any other name.
std::optional<RedwoodName> parse_redwood_name(std::string_view file_name);

// "0000001-000000000000" + extension (".jpg", ".png").
std::string redwood_name(std::int64_t frame, std::int64_t timestamp_us, std::string_view extension);

inline constexpr std::string_view kRedwoodIntrinsicsSuffix = ".intrinsic.json";
inline constexpr std::string_view kRedwoodGroundTruthSuffix = ".gt.log";
inline constexpr std::string_view kRedwoodRecordingSuffix = ".recording.json";

// The sidecar of a scan: the scan's path without ".zip" (or a trailing
// slash) plus suffix.
std::filesystem::path redwood_sidecar(const std::filesystem::path& scan, std::string_view suffix);

}  // namespace objscan::io
