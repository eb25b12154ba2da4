// A well-mixed 64-bit hash of a 64-bit value: the splitmix64 finaliser
// (Steele, Lea, Flood, "Fast splittable pseudorandom number generators",
// OOPSLA 2014). Used for counter-based random numbers (synth noise) and for
// seeds derived from a seed and indices (scene registration pairs).
#pragma once

#include <cstdint>

namespace objscan {

inline std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace objscan
