#include "objscan/io/raw_image.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "objscan/core/error.h"

namespace objscan::io::detail {

namespace {

void check_size(ByteSpan bytes, std::size_t expected, int width, int height, const char* what,
                const std::string& name) {
  if (bytes.size() != expected)
    throw_for_file(name, "{} has {} bytes, a {}x{} image needs {}", what, bytes.size(), width, height, expected);
}

// Source coordinate of output pixel i: two neighbours and the weight of the second.
struct Tap {
  int i0, i1;
  float w1;
};

std::vector<Tap> taps(int n_out, int n_in) {
  std::vector<Tap> t(static_cast<std::size_t>(n_out));
  const double s = static_cast<double>(n_in) / n_out;
  for (int i = 0; i < n_out; ++i) {
    const double x = std::clamp((i + 0.5) * s - 0.5, 0.0, n_in - 1.0);
    const int i0 = static_cast<int>(std::floor(x));
    const int i1 = std::min(i0 + 1, n_in - 1);
    t[static_cast<std::size_t>(i)] = {i0, i1, static_cast<float>(x - i0)};
  }
  return t;
}

std::uint8_t blend(std::uint8_t a, std::uint8_t b, std::uint8_t c, std::uint8_t d, float wx, float wy) {
  const float top = a + wx * (b - a), bottom = c + wx * (d - c);
  return static_cast<std::uint8_t>(std::lround(top + wy * (bottom - top)));
}

}  // namespace

void raw_u16_from_bytes(ByteSpan bytes, int width, int height, ImageU16& out, const std::string& name) {
  check_size(bytes, static_cast<std::size_t>(width) * height * 2, width, height, "raw depth", name);
  out.resize(width, height);
  std::memcpy(out.data(), bytes.data(), bytes.size());  // little-endian host (binary_file.h)
}

void raw_rgb_from_bytes(ByteSpan bytes, int width, int height, ImageRgb8& out, const std::string& name) {
  check_size(bytes, static_cast<std::size_t>(width) * height * 3, width, height, "raw colour", name);
  static_assert(sizeof(Rgb8) == 3);
  out.resize(width, height);
  std::memcpy(out.data(), bytes.data(), bytes.size());
}

void scale_rgb_bilinear(const ImageRgb8& in, int width, int height, ImageRgb8& out) {
  out.resize(width, height);
  if (in.width() == width && in.height() == height) {
    for (int y = 0; y < height; ++y) std::copy(in.row(y), in.row(y) + width, out.row(y));
    return;
  }
  const std::vector<Tap> tx = taps(width, in.width()), ty = taps(height, in.height());
  for (int y = 0; y < height; ++y) {
    const Tap& v = ty[static_cast<std::size_t>(y)];
    const Rgb8* r0 = in.row(v.i0);
    const Rgb8* r1 = in.row(v.i1);
    Rgb8* o = out.row(y);
    for (int x = 0; x < width; ++x) {
      const Tap& u = tx[static_cast<std::size_t>(x)];
      const Rgb8 a = r0[u.i0], b = r0[u.i1], c = r1[u.i0], d = r1[u.i1];
      o[x] = {blend(a.r, b.r, c.r, d.r, u.w1, v.w1), blend(a.g, b.g, c.g, d.g, u.w1, v.w1),
              blend(a.b, b.b, c.b, d.b, u.w1, v.w1)};
    }
  }
}

}  // namespace objscan::io::detail
