#include "objscan/inspect/options.h"

#include <cmath>

#include "objscan/core/error.h"

namespace objscan::inspect {

namespace {
void require_share(double v, const char* name) {
  require(std::isfinite(v) && v >= 0 && v <= 1, "inspect threshold {} must be in [0, 1], got {}", name, v);
}
}  // namespace

void VerdictThresholds::check() const {
  require_share(min_within, "min_within");
  require_share(min_window_within, "min_window_within");
  require_share(max_ghosting, "max_ghosting");
  require_share(max_rejected_share, "max_rejected_share");
  require_share(min_largest_component, "min_largest_component");
  require_share(min_coverage, "min_coverage");
  require(min_within < 1 && min_window_within < 1 && min_largest_component < 1 && min_coverage < 1,
          "inspect thresholds of the form min_* must be below 1");
  require(max_ghosting > 0 && max_rejected_share > 0,
          "inspect thresholds max_ghosting and max_rejected_share must be above 0");
  require(max_extra_pieces >= -1, "inspect threshold max_extra_pieces must be >= -1, got {}", max_extra_pieces);
}

void InspectOptions::check() const {
  consistency.check();
  require(std::isfinite(region_factor) && region_factor >= 0, "inspect region_factor must be >= 0, got {}",
          region_factor);
  require(surface_samples >= 100, "inspect surface_samples must be >= 100, got {}", surface_samples);
  ghosting.check();
  coverage.check();
  require(std::isfinite(min_component_share) && min_component_share > 0 && min_component_share < 1,
          "inspect min_component_share must be in (0, 1), got {}", min_component_share);
  thumbnail.check();
  thresholds.check();
}

}  // namespace objscan::inspect
