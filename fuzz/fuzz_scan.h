// A scan file as a fuzz input: opened as objscan's commands open it and read
// to the end (at most 16 frames), with the frames' statuses as they come.
#pragma once

#include <string_view>

#include "fuzz_input.h"
#include "objscan/core/frame.h"
#include "objscan/io/frame_source.h"

namespace objscan::fuzz {

inline int read_scan(std::string_view name, const std::uint8_t* data, std::size_t size, io::SourceFormat format) {
  const auto path = write_input(name, data, size);
  return expect_typed_errors([&] {
    io::SourceOptions options;
    options.format = format;
    const auto source = io::open_frame_source(path, options);
    RgbdFrame frame;
    for (int k = 0; k < 16; ++k)
      if (source->next(frame) == io::FrameStatus::kEnd) break;
  });
}

}  // namespace objscan::fuzz
