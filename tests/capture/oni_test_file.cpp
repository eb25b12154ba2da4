#include "oni_test_file.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>

namespace objscan::testing {

namespace {

constexpr std::uint32_t kRecordMagic = 0x0052494E;  // "NIR\0"
enum Record : std::uint32_t {
  kIntProperty = 0x03,
  kGeneralProperty = 0x06,
  kNodeDataBegin = 0x08,
  kNodeStateReady = 0x09,
  kNewData = 0x0A,
  kEnd = 0x0B,
  kNodeAdded = 0x0D,
};
constexpr std::int32_t kNodeDepth = 2, kNodeImage = 3;
constexpr std::uint32_t kCodecNone = 'N' | ('O' << 8) | ('N' << 16) | ('E' << 24);
constexpr std::uint64_t kPixelDepthMm = 100, kPixelRgb888 = 200;

// Bytes of one record's fields.
class Fields {
 public:
  template <typename T>
  Fields& put(const T& v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
    return *this;
  }
  Fields& put_string(const std::string& s) {
    put(static_cast<std::uint32_t>(s.size() + 1));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    bytes_.push_back(0);
    return *this;
  }
  Fields& put_bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const std::uint8_t*>(data);
    bytes_.insert(bytes_.end(), p, p + n);
    return *this;
  }
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }

 private:
  std::vector<std::uint8_t> bytes_;
};

class OniWriter {
 public:
  explicit OniWriter(const std::filesystem::path& file) : out_(file, std::ios::binary | std::ios::trunc) {
    if (!out_) throw std::runtime_error("cannot write " + file.string());
  }
  template <typename T>
  void put(const T& v) {
    out_.write(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void header(std::uint64_t max_timestamp, std::uint32_t max_node) {
    out_.write("NI10", 4);
    put<std::uint8_t>(1);   // major
    put<std::uint8_t>(0);   // minor
    put<std::uint16_t>(1);  // maintenance: 1.0.1.0 has 64-bit positions
    put<std::uint32_t>(0);  // build
    put(max_timestamp);
    put(max_node);
  }
  void record(Record type, std::uint32_t node, const Fields& fields, const void* payload = nullptr,
              std::uint32_t payload_size = 0) {
    constexpr std::uint32_t kHeader = 4 * 5 + 8;
    put(kRecordMagic);
    put(static_cast<std::uint32_t>(type));
    put(node);
    put(static_cast<std::uint32_t>(kHeader + fields.bytes().size()));
    put(payload_size);
    put<std::uint64_t>(0);  // undo position: nothing to undo (no seeking back needed)
    out_.write(reinterpret_cast<const char*>(fields.bytes().data()),
               static_cast<std::streamsize>(fields.bytes().size()));
    if (payload_size) out_.write(static_cast<const char*>(payload), payload_size);
  }
  void int_property(std::uint32_t node, const std::string& name, std::uint64_t value) {
    record(kIntProperty, node, Fields().put_string(name).put<std::uint32_t>(8).put(value));
  }
  void general_property(std::uint32_t node, const std::string& name, const void* data, std::uint32_t size) {
    record(kGeneralProperty, node, Fields().put_string(name).put(size).put_bytes(data, size));
  }
  void close() {
    out_.close();
    if (!out_) throw std::runtime_error("write failed");
  }

 private:
  std::ofstream out_;
};

// XnMapOutputMode, XnFieldOfView, XnCropping (XnBool is 32 bits) as OpenNI lays them out.
struct MapOutputMode {
  std::uint32_t x, y, fps;
};
struct FieldOfView {
  double h, v;
};
struct Cropping {
  std::uint32_t enabled;
  std::uint16_t x, y, w, h;
};

void add_node(OniWriter& w, std::uint32_t id, const char* name, std::int32_t type, std::uint64_t pixel_format,
              const PinholeCamera& c, std::uint32_t frames, std::uint64_t first_us, std::uint64_t last_us) {
  w.record(
      kNodeAdded, id,
      Fields().put_string(name).put(type).put(kCodecNone).put(frames).put(first_us).put(last_us).put<std::uint64_t>(0));
  const MapOutputMode mode{static_cast<std::uint32_t>(c.width), static_cast<std::uint32_t>(c.height), 30};
  w.general_property(id, "xnMapOutputMode", &mode, sizeof(mode));
  w.int_property(id, "oniPixelFormat", pixel_format);
  const FieldOfView fov{2.0 * std::atan(0.5 * c.width / c.fx), 2.0 * std::atan(0.5 * c.height / c.fy)};
  w.general_property(id, "xnFOV", &fov, sizeof(fov));
  const Cropping off{0, 0, 0, 0, 0};
  w.general_property(id, "xnCropping", &off, sizeof(off));
  w.record(kNodeStateReady, id, Fields());
}

}  // namespace

void write_oni_test_file(const std::filesystem::path& file, const PinholeCamera& camera,
                         const std::vector<OniTestFrame>& frames) {
  if (frames.empty()) throw std::runtime_error("no frames");
  const auto n = static_cast<std::uint32_t>(frames.size());
  const std::uint64_t first = frames.front().timestamp_us, last = frames.back().timestamp_us;
  OniWriter w(file);
  w.header(last, 1);
  add_node(w, 0, "Depth", kNodeDepth, kPixelDepthMm, camera, n, first, last);
  add_node(w, 1, "Image", kNodeImage, kPixelRgb888, camera, n, first, last);
  for (std::uint32_t id : {0u, 1u}) w.record(kNodeDataBegin, id, Fields().put(n).put(last));
  for (std::uint32_t i = 0; i < n; ++i) {
    const OniTestFrame& f = frames[i];
    if (f.depth_mm.width() != camera.width || f.color.width() != camera.width || f.depth_mm.height() != camera.height ||
        f.color.height() != camera.height)
      throw std::runtime_error("frame size differs from the camera's");
    const Fields data = Fields().put(f.timestamp_us).put(i + 1);
    w.record(kNewData, 0, data, f.depth_mm.data(), static_cast<std::uint32_t>(f.depth_mm.size() * 2));
    w.record(kNewData, 1, data, f.color.data(), static_cast<std::uint32_t>(f.color.size() * 3));
  }
  w.record(kEnd, 0, Fields());
  w.close();
}

}  // namespace objscan::testing
