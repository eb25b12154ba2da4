#include "objscan/io/rosbag.h"

#include <algorithm>
#include <cstring>

#include <fmt/format.h>

#include "objscan/core/error.h"
#include "objscan/io/decompress.h"

namespace objscan::io::detail {

namespace {

constexpr std::string_view kMagic = "#ROSBAG V2.0\n";
constexpr std::uint8_t kOpMessage = 0x02, kOpBagHeader = 0x03, kOpIndex = 0x04, kOpChunk = 0x05, kOpChunkInfo = 0x06,
                       kOpConnection = 0x07;

// Fields "name=value", each after its int32 length.
RecordHeader parse_fields(ByteSpan bytes, const std::string& what) {
  RecordHeader h;
  ByteReader r(bytes, what);
  while (r.remaining() > 0) {
    const std::string field = r.string(r.read<std::uint32_t>(), "a header field");
    const std::size_t eq = field.find('=');
    if (eq == std::string::npos) throw FormatError(fmt::format("{}: header field without '=': \"{}\"", what, field));
    h.fields.emplace_back(field.substr(0, eq), field.substr(eq + 1));
  }
  return h;
}

template <typename T>
T field_value(const RecordHeader& h, std::string_view name, const std::string& what) {
  const std::string* v = h.find(name);
  if (v == nullptr) throw FormatError(fmt::format("{}: the record header has no \"{}\" field", what, name));
  if (v->size() != sizeof(T))
    throw FormatError(fmt::format("{}: field \"{}\" has {} bytes, expected {}", what, name, v->size(), sizeof(T)));
  T out;
  std::memcpy(&out, v->data(), sizeof(T));
  return out;
}

std::string field_string(const RecordHeader& h, std::string_view name, const std::string& what) {
  const std::string* v = h.find(name);
  if (v == nullptr) throw FormatError(fmt::format("{}: the record header has no \"{}\" field", what, name));
  return *v;
}

double ros_time(std::uint32_t sec, std::uint32_t nsec) { return sec + 1e-9 * nsec; }

}  // namespace

const std::string* RecordHeader::find(std::string_view name) const {
  for (const auto& [k, v] : fields)
    if (k == name) return &v;
  return nullptr;
}

RosBag::RosBag(const std::filesystem::path& path) : file_(path) {
  Bytes magic;
  file_.read_at(0, std::min<std::uint64_t>(file_.size(), kMagic.size()), magic, "the bag's first line");
  const std::string line(magic.begin(), magic.end());
  if (!line.starts_with("#ROSBAG V")) throw_for_file(name(), "not a ROS bag (no \"#ROSBAG V\" first line)");
  if (line != kMagic) {
    const std::string version = line.substr(9, line.find('\n') == std::string::npos ? 3 : line.find('\n') - 9);
    throw_for_file(name(), "ROS bag version {}: objscan reads version 2.0 (RealSense recordings)", version);
  }
  walk();
}

void RosBag::walk() {
  bool have_header = false;
  std::uint64_t index_pos = 0;
  Bytes bytes;
  for (std::uint64_t at = kMagic.size(); at < file_.size();) {
    const std::string what = fmt::format("{}: the record at byte {}", name(), at);
    file_.read_at(at, 4, bytes, fmt::format("the record at byte {}", at));
    std::uint32_t header_len;
    std::memcpy(&header_len, bytes.data(), 4);
    file_.read_at(at + 4, header_len + 4ull, bytes, fmt::format("the header of the record at byte {}", at));
    const RecordHeader h = parse_fields(ByteSpan(bytes).first(header_len), what);
    std::uint32_t data_len;
    std::memcpy(&data_len, bytes.data() + header_len, 4);
    const std::uint64_t data_at = at + 8 + header_len;
    if (data_at + data_len > file_.size())
      throw_for_file(name(), "truncated: the record at byte {} needs bytes {}..{}, but the file ends at {}", at,
                     data_at, data_at + data_len, file_.size());
    const auto op = field_value<std::uint8_t>(h, "op", what);
    if (op == kOpChunk) {
      add_chunk(data_at, data_len, h);
    } else if (op == kOpIndex || op == kOpConnection) {
      file_.read_at(data_at, data_len, bytes, what);
      if (op == kOpIndex)
        add_index(h, bytes, at);
      else
        add_connection(h, bytes, at);
    } else if (op == kOpBagHeader) {
      have_header = true;
      index_pos = field_value<std::uint64_t>(h, "index_pos", what);
    } else if (op != kOpChunkInfo && op != kOpMessage) {
      throw_for_file(name(), "the record at byte {} has an unknown op code 0x{:02x}", at, op);
    }
    at = data_at + data_len;
  }
  if (!have_header) throw_for_file(name(), "the bag has no bag header record");
  if (index_pos == 0 || connections_.empty())
    throw_for_file(name(),
                   "the bag has no index (its recording did not finish, or it is truncated); "
                   "`rosbag reindex` rebuilds it");
  std::stable_sort(messages_.begin(), messages_.end(),
                   [](const BagMessage& a, const BagMessage& b) { return a.time_s < b.time_s; });
}

void RosBag::add_chunk(std::uint64_t data_offset, std::uint32_t data_size, const RecordHeader& h) {
  const std::string what = fmt::format("{}: the chunk at byte {}", name(), data_offset);
  const std::string c = field_string(h, "compression", what);
  Chunk chunk{data_offset, data_size, field_value<std::uint32_t>(h, "size", what), Compression::kNone};
  if (c == "bz2")
    chunk.compression = Compression::kBz2;
  else if (c == "lz4")
    chunk.compression = Compression::kLz4;
  else if (c != "none")
    throw FormatError(fmt::format("{}: unknown compression \"{}\" (none, bz2, lz4)", what, c));
  if (chunk.compression == Compression::kNone && chunk.size != data_size)
    throw FormatError(fmt::format("{}: uncompressed chunk of {} bytes says size={}", what, data_size, chunk.size));
  chunks_.push_back(chunk);
}

void RosBag::add_index(const RecordHeader& h, ByteSpan data, std::uint64_t at) {
  const std::string what = fmt::format("{}: the index record at byte {}", name(), at);
  if (chunks_.empty()) throw FormatError(what + ": index data before any chunk");
  const auto version = field_value<std::uint32_t>(h, "ver", what);
  if (version != 1) throw FormatError(fmt::format("{}: index data version {}, expected 1", what, version));
  const auto conn = field_value<std::uint32_t>(h, "conn", what);
  const auto count = field_value<std::uint32_t>(h, "count", what);
  ByteReader r(data, what);
  const auto chunk = static_cast<std::uint32_t>(chunks_.size() - 1);
  for (std::uint32_t i = 0; i < count; ++i) {
    const auto sec = r.read<std::uint32_t>();
    const auto nsec = r.read<std::uint32_t>();
    const auto offset = r.read<std::uint32_t>();
    if (offset >= chunks_.back().size)
      throw FormatError(
          fmt::format("{}: message offset {} beyond its chunk's {} bytes", what, offset, chunks_.back().size));
    messages_.push_back({conn, ros_time(sec, nsec), chunk, offset});
  }
}

void RosBag::add_connection(const RecordHeader& h, ByteSpan data, std::uint64_t at) {
  const std::string what = fmt::format("{}: the connection record at byte {}", name(), at);
  const RecordHeader c = parse_fields(data, what);
  BagConnection conn{field_value<std::uint32_t>(h, "conn", what), field_string(h, "topic", what),
                     field_string(c, "type", what)};
  for (const BagConnection& known : connections_)
    if (known.id == conn.id) return;  // a connection may be written twice
  connections_.push_back(std::move(conn));
}

std::vector<BagMessage> RosBag::messages(std::uint32_t id) const {
  std::vector<BagMessage> out;
  for (const BagMessage& m : messages_)
    if (m.connection == id) out.push_back(m);
  return out;
}

std::string RosBag::describe(const BagMessage& m) const {
  for (const BagConnection& c : connections_)
    if (c.id == m.connection) return fmt::format("{}:{}@{:.6f}s", name(), c.topic, m.time_s);
  return fmt::format("{}:connection {}@{:.6f}s", name(), m.connection, m.time_s);
}

const Bytes& RosBag::chunk_bytes(std::uint32_t index) {
  for (const Cached& c : cache_)
    if (c.chunk == index) return c.bytes;
  Cached& slot = cache_[next_slot_];
  next_slot_ = 1 - next_slot_;
  slot.chunk = UINT32_MAX;
  const Chunk& chunk = chunks_[index];
  const std::string what = fmt::format("{}: the chunk at byte {}", name(), chunk.data_offset);
  if (chunk.compression == Compression::kNone) {
    file_.read_at(chunk.data_offset, chunk.data_size, slot.bytes, what);
  } else {
    file_.read_at(chunk.data_offset, chunk.data_size, compressed_, what);
    if (chunk.compression == Compression::kBz2)
      bz2_decompress(compressed_, chunk.size, slot.bytes, what);
    else
      lz4_frame_decompress(compressed_, chunk.size, slot.bytes, what);
  }
  slot.chunk = index;
  return slot.bytes;
}

void RosBag::read_message(const BagMessage& m, Bytes& out) {
  const Bytes& chunk = chunk_bytes(m.chunk);
  const std::string what = describe(m);
  ByteReader r(ByteSpan(chunk).subspan(m.offset), what);
  const std::uint32_t header_len = r.read<std::uint32_t>();
  const RecordHeader h = parse_fields(r.take(header_len, "the message header"), what);
  if (field_value<std::uint8_t>(h, "op", what) != kOpMessage)
    throw FormatError(what + ": the index points at no message");
  if (field_value<std::uint32_t>(h, "conn", what) != m.connection)
    throw FormatError(what + ": the index points at another connection's message");
  const ByteSpan data = r.take(r.read<std::uint32_t>(), "the message data");
  out.assign(data.begin(), data.end());
}

}  // namespace objscan::io::detail
