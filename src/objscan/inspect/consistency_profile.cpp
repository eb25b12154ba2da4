#include "objscan/inspect/consistency_profile.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "objscan/core/error.h"

namespace objscan::inspect {

eval::ConsistencyOptions default_consistency_options() {
  eval::ConsistencyOptions o;
  o.tsdf.voxel_size_m = 0.01;
  o.tsdf.sdf_trunc_m = 0.04;
  o.every = 2;
  o.pixel_step = 4;
  o.within_m = 0.01;
  o.noise_sigma_per_m = 1.5e-3;  // Kinect v1 / PrimeSense (Khoshelham & Elberink 2012)
  o.noise_k = 3.0;
  o.decode_once = true;
  return o;
}

void ProfileOptions::check() const {
  consistency.check();
  require(std::isfinite(window_share) && window_share > 0 && window_share <= 1,
          "consistency window_share must be in (0, 1], got {}", window_share);
  require(min_window >= 1, "consistency min_window must be >= 1, got {}", min_window);
}

std::size_t profile_stride(std::optional<std::size_t> frames, const ProfileOptions& o) {
  if (!frames || o.max_frames == 0 || *frames <= o.max_frames) return 1;
  return (*frames + o.max_frames - 1) / o.max_frames;
}

namespace {

ConsistencyWindow window(const std::vector<eval::FrameConsistency>& f, std::size_t begin, std::size_t end) {
  ConsistencyWindow w;
  w.first_index = f[begin].index;
  w.last_index = f[end - 1].index;
  w.frames = end - begin;
  double within = 0.0, points = 0.0;
  std::vector<double> medians;
  for (std::size_t i = begin; i < end; ++i) {
    within += f[i].within * double(f[i].points);
    points += double(f[i].points);
    medians.push_back(f[i].median_m);
  }
  w.within = points > 0 ? within / points : 0.0;
  const auto mid = medians.begin() + static_cast<std::ptrdiff_t>(medians.size() / 2);
  std::nth_element(medians.begin(), mid, medians.end());
  w.median_m = *mid;
  return w;
}

}  // namespace

ConsistencyProfile measure_profile(io::FrameSource& source, const Trajectory& trajectory, std::size_t stride,
                                   const ProfileOptions& o) {
  o.check();
  const auto t0 = std::chrono::steady_clock::now();
  ConsistencyProfile p;
  p.stride = stride;
  p.within_m = o.consistency.within_m;
  p.consistency = eval::measure_consistency(source, trajectory, o.consistency);
  const std::vector<eval::FrameConsistency>& f = p.consistency.frames;
  if (!f.empty()) {
    const std::size_t n = f.size();
    const std::size_t len =
        std::min(n, std::max(o.min_window, static_cast<std::size_t>(std::lround(o.window_share * double(n)))));
    p.worst = window(f, 0, len);
    for (std::size_t b = 1; b + len <= n; ++b) {  // sliding: the worst of all
      const ConsistencyWindow w = window(f, b, b + len);
      if (w.within < p.worst.within) p.worst = w;
    }
    for (std::size_t b = 0; b < n; b += len) p.windows.push_back(window(f, b, std::min(n, b + len)));
  }
  p.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return p;
}

nlohmann::json to_json(const ConsistencyProfile& p) {
  const auto w = [](const ConsistencyWindow& x) {
    return nlohmann::json{{"first_frame", x.first_index},
                          {"last_frame", x.last_index},
                          {"frames", x.frames},
                          {"within", x.within},
                          {"median_mm", 1e3 * x.median_m}};
  };
  nlohmann::json windows = nlohmann::json::array(), frames = nlohmann::json::array();
  for (const ConsistencyWindow& x : p.windows) windows.push_back(w(x));
  for (const eval::FrameConsistency& f : p.consistency.frames)
    frames.push_back({{"frame", f.index}, {"median_mm", 1e3 * f.median_m}, {"within", f.within}});
  const eval::Consistency& c = p.consistency;
  return {{"within_mm", 1e3 * p.within_m},
          {"within", c.within},
          {"median_mm", 1e3 * c.median_m},
          {"p90_mm", 1e3 * c.p90_m},
          {"frames_fused", c.frames_fused},
          {"frames_measured", c.frames_measured},
          {"stride", p.stride},
          {"points", c.points},
          {"worst_window", w(p.worst)},
          {"windows", windows},
          {"frames", frames},
          {"seconds", p.seconds}};
}

}  // namespace objscan::inspect
