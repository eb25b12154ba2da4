// Colour-to-depth registration (color_registration.h).
#include "objscan/tracking/color_registration.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <sstream>
#include <vector>

#include "objscan/core/error.h"
#include "objscan/core/parallel.h"

namespace objscan::tracking {

ColorRegistration ColorRegistration::kinect_v1() {
  ColorRegistration r;
  r.enabled = true;
  r.depth_to_color_m = Eigen::Vector3d(-0.025, 0.0, 0.0);
  return r;
}

void ColorRegistration::check() const {
  if (!enabled) return;
  for (const auto& [v, name] : {std::pair{fx, "fx"}, std::pair{fy, "fy"}})
    require(std::isfinite(v) && v > 0.0, "color_registration {} must be > 0, got {}", name, v);
  require(std::isfinite(cx) && std::isfinite(cy), "color_registration cx, cy must be finite");
  require(depth_to_color_m.allFinite() && depth_to_color_m.norm() < 1.0,
          "color_registration depth_to_color_m must be finite and under 1 m");
}

ColorRegistration color_registration_for(const std::string& text, bool source_color_registered) {
  if (text != "auto") return parse_color_registration(text);
  return source_color_registered ? ColorRegistration{} : ColorRegistration::kinect_v1();
}

ColorRegistration color_registration_for(const std::string& text, bool source_color_registered,
                                         const std::optional<ColorRegistration>& source_camera) {
  if (text == "auto" && !source_color_registered && source_camera) return *source_camera;
  return color_registration_for(text, source_color_registered);
}

ColorRegistration parse_color_registration(const std::string& text) {
  if (text == "none") return {};
  if (text == "kinect1") return ColorRegistration::kinect_v1();
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    double x = 0.0;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    require(used > 0 && used == item.size(), "colour registration '{}': '{}' is not a number", text, item);
    v.push_back(x);
  }
  require(v.size() == 7, "colour registration '{}': expected none, kinect1 or fx,fy,cx,cy,tx,ty,tz", text);
  ColorRegistration r;
  r.enabled = true;
  r.fx = v[0], r.fy = v[1], r.cx = v[2], r.cy = v[3];
  r.depth_to_color_m = Eigen::Vector3d(v[4], v[5], v[6]);
  r.check();
  return r;
}

namespace {

// Per pixel: where it lands in the colour image (clamped to the interior),
// as the top-left texel and the bilinear fractions; sample(x, y, x0, y0, ax,
// ay) writes the output pixel. Float maths: the rounding is far below a pixel.
// The coordinates of runs of kRun pixels first (a fixed trip count: the loop
// vectorises at -O2), then their samples.
template <typename Sample>
void resample_rows(const ImageF& depth_m, int w, int h, const PinholeCamera& cam, const ColorRegistration& r,
                   Sample&& sample) {
  require(depth_m.width() == w && depth_m.height() == h && cam.width == w && cam.height == h,
          "register_color: colour {}x{}, depth {}x{}, camera {}x{}", w, h, depth_m.width(), depth_m.height(), cam.width,
          cam.height);
  const detail::ColorProjection p = detail::color_projection(cam, r);
  const float umax = float(w - 1) - 1e-3f, vmax = float(h - 1) - 1e-3f;
  constexpr int kRun = 16;
  parallel_rows(h, [&](int y) {
    const float* d = depth_m.row(y);
    const auto run = [&](int x0, int n) {  // pixels [x0, x0 + n), n <= kRun
      float u[kRun], v[kRun];
      for (int k = 0; k < n; ++k) {
        const Eigen::Vector2f c = detail::color_coordinate(float(x0 + k), float(y), d[x0 + k], p);
        u[k] = std::clamp(c.x(), 0.0f, umax);
        v[k] = std::clamp(c.y(), 0.0f, vmax);
      }
      for (int k = 0; k < n; ++k) {
        const int tx = int(u[k]), ty = int(v[k]);
        sample(x0 + k, y, tx, ty, u[k] - float(tx), v[k] - float(ty));
      }
    };
    for_each_run<kRun>(w, run);
  });
}

inline float lerp2(float a, float b, float c, float d, float ax, float ay) {
  return (1 - ay) * ((1 - ax) * a + ax * b) + ay * ((1 - ax) * c + ax * d);
}

}  // namespace

void register_color(const ImageF& depth_m, const ImageRgb8& color, const PinholeCamera& depth_camera,
                    const ColorRegistration& r, ImageRgb8& out) {
  out.resize(color.width(), color.height());
  resample_rows(depth_m, color.width(), color.height(), depth_camera, r,
                [&](int x, int y, int x0, int y0, float ax, float ay) {
                  const Rgb8* a = color.row(y0) + x0;
                  const Rgb8* c = color.row(y0 + 1) + x0;
                  const int wx = int(ax * 256.0f + 0.5f), wy = int(ay * 256.0f + 0.5f);
#if defined(__SSE2__)
                  if (x0 + 2 < color.width()) {  // the 8-byte loads stay inside the rows
                    out.row(y)[x] = detail::bilinear_rgb8_sse2(a, c, wx, wy);
                    return;
                  }
#endif
                  out.row(y)[x] = detail::bilinear_rgb8(a, c, wx, wy);
                });
}

void register_intensity(const ImageF& depth_m, const ImageF& intensity, const PinholeCamera& depth_camera,
                        const ColorRegistration& r, ImageF& out) {
  out.resize(intensity.width(), intensity.height());
  resample_rows(depth_m, intensity.width(), intensity.height(), depth_camera, r,
                [&](int x, int y, int x0, int y0, float ax, float ay) {
                  const float* a = intensity.row(y0) + x0;
                  const float* c = intensity.row(y0 + 1) + x0;
                  out.row(y)[x] = lerp2(a[0], a[1], c[0], c[1], ax, ay);
                });
}

}  // namespace objscan::tracking
