// How a command opens a scan: the options of `objscan info` (and the scan
// options of reconstruct and integrate; the Python module's open_scan) as
// one table, to io::SourceOptions; and `objscan info`'s JSON.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include <nlohmann/json.hpp>

#include "objscan/commands/option_table.h"
#include "objscan/io/frame_source.h"
#include "objscan/io/scan_summary.h"

namespace objscan::commands {

struct ScanSettings {
  std::string format = "auto";        // io::parse_source_format
  std::string intrinsics;             // an intrinsics file (io/intrinsics_io.h), overriding the scan's
  std::string camera;                 // "fx,fy,cx,cy", overriding the scan's intrinsics
  std::optional<double> depth_scale;  // raw depth units per metre, overriding the scan's
  std::int64_t stride = 1;            // io::FrameSelection
  std::optional<std::int64_t> first, last;

  static std::span<const Option<ScanSettings>> options();
  // The source options (compute_intensity off: the pipelines make it).
  // Throws InvalidArgument naming the option for bad values.
  io::SourceOptions source_options() const;
};

// "fx,fy,cx,cy" (the size comes from the images); InvalidArgument otherwise.
PinholeCamera parse_camera(const std::string& text);

// `objscan info --json`: what io::summarize_scan found.
nlohmann::json scan_summary_json(const io::ScanSummary& summary);

}  // namespace objscan::commands
