// The recording's sidecar, <folder>/<name>.recording.json, beside the
// recording (the <name>.partial/ folder while it runs, then <name>.zip or
// <name>/): the device, camera, intrinsics, serial, whether colour is
// registered to depth, when it started, frames written and dropped (device
// gaps, queue overflow), why it stopped, the app; and what the operator says
// of it in the recordings mode (stationary / handheld, category, good / bad).
// io's Redwood reader reads its "color_registered" (io/redwood_format.h).
// Written whole and renamed into place (tmp + rename), so a reader never
// sees half of one.
#pragma once

#include <cstdint>
#include <ctime>
#include <filesystem>
#include <string>
#include <string_view>

#include "objscan/capture/device.h"
#include "objscan/capture/disk.h"

namespace objscan::capture {

struct RecordingSidecar {
  std::string name;                                            // the recording's name (its files are <name>.*)
  std::string state = "recording";                             // recording, complete, recovered
  std::string layout = "zip";                                  // zip (<name>.zip, stored) or folder (<name>/)
  DeviceInfo device;                                           // what recorded it (camera, intrinsics, registration)
  std::string start_time;                                      // UTC, ISO 8601 ("2016-01-01T12:00:00Z")
  double start_unix_s = 0.0;                                   // the same, seconds since 1970
  std::int64_t frames = 0;                                     // complete frames in the recording
  std::int64_t first_frame = 0, last_frame = 0;                // device frame numbers
  std::int64_t first_timestamp_us = 0, last_timestamp_us = 0;  // device timestamps
  std::int64_t dropped_device = 0;                             // frames the device's numbering skipped
  std::int64_t dropped_queue = 0;                              // frames dropped because the encoders fell behind
  std::int64_t torn_frames = 0;                                // recovery: frames cut short by a crash, dropped
  std::uint64_t bytes = 0;                                     // bytes of the frames' files
  std::string stop_reason;  // requested, frames, seconds, device ended, disk full, write failed, crash
  std::string stop_detail;  // the error, or what the recovery did
  int jpeg_quality = 0, png_level = 0, encoders = 0;  // how it was encoded
  std::string app;                                    // "objscan 0.1.0"
  std::string mode = "unknown";                       // stationary, handheld, unknown (the paper's two kinds of scan)
  std::string category;                               // the object's category (empty: none)
  std::string mark = "none";                          // good, bad, none

  std::int64_t dropped() const { return dropped_device + dropped_queue; }
  // From the first to the last frame's timestamp, plus one frame period.
  double duration_s() const;
};

// "2016-01-01T12:00:00Z": a time as the sidecar writes it (UTC, ISO 8601).
std::string utc_time_text(std::time_t t);

// <folder>/<name>.recording.json
std::filesystem::path sidecar_path(const std::filesystem::path& folder, std::string_view name);

// The JSON text of a sidecar.
std::string sidecar_json(const RecordingSidecar& s);
// Parses it; FormatError naming `origin` for text that is not a sidecar.
RecordingSidecar parse_sidecar(const std::string& text, const std::string& origin);

// Written with `write` (the recorder's, so that a failing disk fails
// sidecars too); default write_whole_file.
void write_sidecar(const std::filesystem::path& file, const RecordingSidecar& s, const WriteFile& write = {});
// FormatError / IoError naming the file.
RecordingSidecar read_sidecar(const std::filesystem::path& file);

// Validations the recordings mode uses.
bool valid_mode(std::string_view mode);  // stationary, handheld, unknown
bool valid_mark(std::string_view mark);  // good, bad, none

}  // namespace objscan::capture
