// Segmentation masks as files: one 8-bit PNG per frame, DIR/NNNNNN.png (the
// frame index), the object's pixels 255, the hands' 128, the rest 0
// (reconstruct --save-masks, and synth --save-masks for the true ones).
#pragma once

#include <cstdint>
#include <filesystem>

#include "objscan/core/image.h"

namespace objscan::segment {

inline constexpr std::uint8_t kMaskObject = 255;
inline constexpr std::uint8_t kMaskHand = 128;
inline constexpr std::uint8_t kMaskOther = 0;

// DIR/000042.png for frame 42.
std::filesystem::path mask_file(const std::filesystem::path& dir, std::int64_t index);

// How well a mask matches the truth, on the object's pixels.
struct MaskScore {
  std::size_t true_object = 0;     // object pixels in the truth
  std::size_t found_object = 0;    // object pixels in the mask
  std::size_t both = 0;            // in both
  std::size_t hand_as_object = 0;  // the truth's hand pixels the mask calls object
  double iou() const;              // both / (true + found - both); 1 for two empty masks
  double precision() const;        // both / found (1 if none found)
  double recall() const;           // both / true (1 if none true)
};
// Compares two masks of the same size (kMaskObject / kMaskHand values).
MaskScore score_mask(const ImageU8& mask, const ImageU8& truth);

}  // namespace objscan::segment
