#include "objscan/core/camera.h"

#include <cmath>

#include <fmt/format.h>

#include "objscan/core/error.h"

namespace objscan {

void PinholeCamera::check() const {
  require(width > 0 && height > 0, "camera: image size {}x{} is not positive", width, height);
  require(std::isfinite(fx) && std::isfinite(fy) && fx > 0 && fy > 0,
          "camera: focal lengths fx={} fy={} must be positive", fx, fy);
  require(std::isfinite(cx) && std::isfinite(cy) && cx > -0.5 * width && cx < 1.5 * width &&
              cy > -0.5 * height && cy < 1.5 * height,
          "camera: principal point ({}, {}) is far outside the {}x{} image", cx, cy, width,
          height);
}

PinholeCamera PinholeCamera::primesense(int width, int height) {
  PinholeCamera c;
  c.fx *= width / 640.0;
  c.fy *= height / 480.0;
  c.cx = width / 2.0 - 0.5;
  c.cy = height / 2.0 - 0.5;
  c.width = width;
  c.height = height;
  return c;
}

PinholeCamera PinholeCamera::scaled(double factor) const {
  require(factor > 0, "camera: scale factor {} must be positive", factor);
  PinholeCamera c = *this;
  c.fx = fx * factor;
  c.fy = fy * factor;
  c.cx = (cx + 0.5) * factor - 0.5;
  c.cy = (cy + 0.5) * factor - 0.5;
  c.width = static_cast<int>(std::lround(width * factor));
  c.height = static_cast<int>(std::lround(height * factor));
  return c;
}

Eigen::Matrix3d PinholeCamera::K() const {
  Eigen::Matrix3d k;
  k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return k;
}

std::string PinholeCamera::to_string() const {
  return fmt::format("{}x{} fx={} fy={} cx={} cy={}", width, height, fx, fy, cx, cy);
}

}  // namespace objscan
