// Digests that tie a stage's outputs to the input and options that made them
// (resume: a stage whose stored digest matches is not run again).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include <fmt/format.h>

namespace objscan::hifi {

// 64-bit FNV-1a of `text` as 16 hex digits (stable across platforms and runs).
inline std::string digest(std::string_view text) {
  std::uint64_t h = 14695981039346656037ull;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return fmt::format("{:016x}", h);
}

}  // namespace objscan::hifi
