// ROS bag format 2.0 (http://wiki.ros.org/Bags/Format/2.0), as RealSense
// Viewer and librealsense's recorder write it. A bag is "#ROSBAG V2.0\n" and
// records; each record is an int32 header length, a header of fields (an
// int32 length, then "name=value", the value binary), an int32 data length
// and the data. Op codes: 0x03 bag header (index_pos, conn_count,
// chunk_count), 0x05 chunk (compression none | bz2 | lz4 (the LZ4 frame
// format), size = uncompressed bytes; its data are message data (0x02: conn,
// time) and connection records), 0x04 index data after each chunk (ver 1,
// conn, count; count x (time, offset of the message in the uncompressed
// chunk)), 0x07 connection (conn, topic; data = the connection header:
// topic, type, md5sum, message_definition) and 0x06 chunk info, the last two
// after index_pos.
//
// RosBag walks the top-level records once, skipping chunk data, so opening a
// large bag costs little; a chunk is decompressed only when a message in it
// is read (the last two are kept). Internal to io.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "objscan/io/binary_file.h"

namespace objscan::io::detail {

struct BagConnection {
  std::uint32_t id = 0;
  std::string topic;
  std::string type;  // "sensor_msgs/Image", ...
};

struct BagMessage {
  std::uint32_t connection = 0;
  double time_s = 0.0;       // the record's time (sec + nsec)
  std::uint32_t chunk = 0;   // index into the bag's chunks
  std::uint32_t offset = 0;  // of its message data record in the uncompressed chunk
};

// A record header: its fields, values as raw bytes.
struct RecordHeader {
  std::vector<std::pair<std::string, std::string>> fields;
  // The value of field `name`, or null.
  const std::string* find(std::string_view name) const;
};

class RosBag {
 public:
  // Throws IoError if the file cannot be read, FormatError naming it if it
  // is no ROS bag 2.0, is truncated, or has no index (a recording that did
  // not finish).
  explicit RosBag(const std::filesystem::path& path);

  const std::string& name() const { return file_.name(); }
  const std::vector<BagConnection>& connections() const { return connections_; }
  // The messages of connection `id`, ordered by time.
  std::vector<BagMessage> messages(std::uint32_t id) const;
  // A message's serialised data into `out` (decompressing its chunk).
  void read_message(const BagMessage& message, Bytes& out);
  // "<bag>:<topic>@<time>s", for messages.
  std::string describe(const BagMessage& message) const;

 private:
  enum class Compression { kNone, kBz2, kLz4 };
  struct Chunk {
    std::uint64_t data_offset = 0;
    std::uint32_t data_size = 0;
    std::uint32_t size = 0;  // uncompressed
    Compression compression = Compression::kNone;
  };
  struct Cached {
    std::uint32_t chunk = UINT32_MAX;
    Bytes bytes;
  };

  void walk();
  void add_chunk(std::uint64_t data_offset, std::uint32_t data_size, const RecordHeader& h);
  void add_index(const RecordHeader& h, ByteSpan data, std::uint64_t at);
  void add_connection(const RecordHeader& h, ByteSpan data, std::uint64_t at);
  const Bytes& chunk_bytes(std::uint32_t chunk);

  BinaryFile file_;
  std::vector<Chunk> chunks_;
  std::vector<BagConnection> connections_;
  std::vector<BagMessage> messages_;  // every indexed message, in file order
  Cached cache_[2];
  int next_slot_ = 0;
  Bytes compressed_;
};

}  // namespace objscan::io::detail
