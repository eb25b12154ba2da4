// Raw pixel buffers of the recordings (.klg, .sens, RealSense .bag) into
// images, and the scaling of a second camera's colour to the depth size.
// Internal to io.
#pragma once

#include <string>

#include "objscan/core/image.h"
#include "objscan/io/image_codec.h"

namespace objscan::io::detail {

// width x height little-endian uint16, row-major, exactly; else FormatError naming `name`.
void raw_u16_from_bytes(ByteSpan bytes, int width, int height, ImageU16& out, const std::string& name);
// width x height RGB8, row-major, exactly; else FormatError naming `name`.
void raw_rgb_from_bytes(ByteSpan bytes, int width, int height, ImageRgb8& out, const std::string& name);

// `in` resampled to width x height, bilinear, clamped at the borders; pixel
// centres map as (u_out + 0.5) = (u_in + 0.5) * width / in.width() (so a
// camera's fx scales by width / in.width() and cx + 0.5 likewise). The same
// size is a copy. Reuses out's buffer.
void scale_rgb_bilinear(const ImageRgb8& in, int width, int height, ImageRgb8& out);

}  // namespace objscan::io::detail
