#include "objscan/segment/masks.h"

#include <fmt/format.h>

#include "objscan/core/error.h"

namespace objscan::segment {

std::filesystem::path mask_file(const std::filesystem::path& dir, std::int64_t index) {
  return dir / fmt::format("{:06d}.png", index);
}

double MaskScore::iou() const {
  const std::size_t either = true_object + found_object - both;
  return either == 0 ? 1.0 : static_cast<double>(both) / static_cast<double>(either);
}
double MaskScore::precision() const {
  return found_object == 0 ? 1.0 : static_cast<double>(both) / static_cast<double>(found_object);
}
double MaskScore::recall() const {
  return true_object == 0 ? 1.0 : static_cast<double>(both) / static_cast<double>(true_object);
}

MaskScore score_mask(const ImageU8& mask, const ImageU8& truth) {
  require(mask.width() == truth.width() && mask.height() == truth.height(),
          "score_mask: masks of different sizes ({}x{} and {}x{})", mask.width(), mask.height(), truth.width(),
          truth.height());
  MaskScore s;
  for (int y = 0; y < mask.height(); ++y)
    for (int x = 0; x < mask.width(); ++x) {
      const bool found = mask(x, y) == kMaskObject;
      const bool is = truth(x, y) == kMaskObject;
      s.found_object += found;
      s.true_object += is;
      s.both += found && is;
      s.hand_as_object += found && truth(x, y) == kMaskHand;
    }
  return s;
}

}  // namespace objscan::segment
