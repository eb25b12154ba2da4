// The compressions of the recording formats, through Debian's libraries:
// zlib streams (RFC 1950; .klg and .sens depth), bzip2 and the LZ4 frame
// format (https://github.com/lz4/lz4/blob/dev/doc/lz4_Frame_format.md; ROS
// bag chunks). Each writes exactly `expected_size` bytes into `out` (its
// capacity reused; grown as data is produced, so that a size from a corrupt
// header costs no memory the data does not fill) or throws FormatError
// naming `name`: corrupt data, or data that decompresses to another size.
#pragma once

#include <cstddef>
#include <string>

#include "objscan/io/image_codec.h"

namespace objscan::io::detail {

void zlib_decompress(ByteSpan in, std::size_t expected_size, Bytes& out, const std::string& name);
void bz2_decompress(ByteSpan in, std::size_t expected_size, Bytes& out, const std::string& name);
void lz4_frame_decompress(ByteSpan in, std::size_t expected_size, Bytes& out, const std::string& name);

}  // namespace objscan::io::detail
