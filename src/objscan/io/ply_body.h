// Sources of PLY body values (internal to io): one for binary bodies of
// either byte order, one for ascii bodies. Both return every value as a
// double (exact for all PLY types) and throw FormatError naming the file and
// the element being read when the data ends early or is not a number.
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "objscan/core/error.h"
#include "objscan/io/ply_header.h"
#include "objscan/io/text_lines.h"

namespace objscan::io::detail {

// Where a body reader is, for error messages.
struct PlyWhere {
  const std::string* file = nullptr;
  std::string_view element;
  std::size_t item = 0;
  std::size_t count = 0;
  std::string describe() const {
    return fmt::format("element '{}' (item {} of {})", element, item, count);
  }
};

class PlyBinarySource {
 public:
  static constexpr bool kAscii = false;
  PlyBinarySource(std::string_view data, bool big_endian, PlyWhere& where)
      : data_(data), swap_(big_endian != (std::endian::native == std::endian::big)), where_(where) {}

  double read(PlyType t) {
    const std::size_t n = ply_type_size(t);
    if (data_.size() - pos_ < n) truncated();
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, n);
    pos_ += n;
    if (swap_) std::reverse(b, b + n);
    return decode(t, b);
  }
  void skip(std::size_t bytes) {
    if (data_.size() - pos_ < bytes) truncated();
    pos_ += bytes;
  }
  std::size_t remaining() const { return data_.size() - pos_; }
  // Values in the machine's byte order (no swap needed): the packed fast paths of ply.cpp.
  bool native() const { return !swap_; }
  // The next `bytes` bytes of the body, consumed.
  const char* take(std::size_t bytes) {
    if (data_.size() - pos_ < bytes) truncated();
    const char* p = data_.data() + pos_;
    pos_ += bytes;
    return p;
  }

  [[noreturn]] void truncated() const {
    throw FormatError(fmt::format("{}: truncated PLY: the binary body ends in {}", *where_.file,
                                  where_.describe()));
  }

 private:
  template <typename T>
  static double as(const unsigned char* b) {
    T v;
    std::memcpy(&v, b, sizeof(T));
    return static_cast<double>(v);
  }
  static double decode(PlyType t, const unsigned char* b) {
    switch (t) {
      case PlyType::kInt8: return as<std::int8_t>(b);
      case PlyType::kUint8: return as<std::uint8_t>(b);
      case PlyType::kInt16: return as<std::int16_t>(b);
      case PlyType::kUint16: return as<std::uint16_t>(b);
      case PlyType::kInt32: return as<std::int32_t>(b);
      case PlyType::kUint32: return as<std::uint32_t>(b);
      case PlyType::kFloat32: return as<float>(b);
      case PlyType::kFloat64: return as<double>(b);
    }
    return 0.0;
  }

  std::string_view data_;
  std::size_t pos_ = 0;
  bool swap_;
  PlyWhere& where_;
};

class PlyAsciiSource {
 public:
  static constexpr bool kAscii = true;
  PlyAsciiSource(std::string_view data, int first_line, PlyWhere& where)
      : data_(data), line_(first_line), where_(where) {}

  double read(PlyType) {
    const std::string_view tok = next_token();
    double v;
    if (!parse_double(tok, v))
      throw FormatError(fmt::format("{}:{}: PLY: expected a number in {}, found \"{}\"", *where_.file,
                                    line_, where_.describe(), tok));
    return v;
  }
  std::size_t remaining() const { return data_.size() - pos_; }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }
  std::string_view next_token() {
    while (pos_ < data_.size() && is_space(data_[pos_])) {
      if (data_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ == data_.size())
      throw FormatError(fmt::format("{}: truncated PLY: the ascii body ends in {}", *where_.file,
                                    where_.describe()));
    const std::size_t start = pos_;
    while (pos_ < data_.size() && !is_space(data_[pos_])) ++pos_;
    return data_.substr(start, pos_ - start);
  }

  std::string_view data_;
  std::size_t pos_ = 0;
  int line_;
  PlyWhere& where_;
};

}  // namespace objscan::io::detail
