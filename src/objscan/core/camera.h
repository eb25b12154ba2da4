// Pinhole camera model without distortion. Pixel (u, v) has its centre at
// integer coordinates; the principal point is (cx, cy). The camera looks
// along +z, x right, y down (the OpenCV / Kinect convention).
#pragma once

#include <string>

#include <Eigen/Core>

namespace objscan {

// floor(v) as an int, for |v| < 2^31: a truncation and a correction, where
// std::floor is a libm call on x86-64 without SSE4.1 (the default target).
inline int floor_to_int(float v) {
  const int i = static_cast<int>(v);
  return i - (v < static_cast<float>(i));
}

struct PinholeCamera {
  double fx = 525.0;  // focal length along x, pixels
  double fy = 525.0;  // focal length along y, pixels
  double cx = 319.5;  // principal point x, pixels
  double cy = 239.5;  // principal point y, pixels
  int width = 640;    // image width, pixels
  int height = 480;   // image height, pixels

  // The PrimeSense Carmine of the Redwood dataset (and ICL-NUIM, TUM defaults).
  static PinholeCamera primesense() { return {}; }
  // The same at another image size with the same field of view (focal
  // lengths scaled per axis, principal point at the image centre): synthetic
  // scans at 320x240 and the like.
  static PinholeCamera primesense(int width, int height);

  // Throws InvalidArgument if the model is not usable (non-positive focal
  // lengths or size, principal point far outside the image).
  void check() const;

  // Projects a point in the camera frame to pixel coordinates (z must be > 0).
  template <typename S>
  Eigen::Matrix<S, 2, 1> project(const Eigen::Matrix<S, 3, 1>& p_in_camera) const {
    const S inv_z = S(1) / p_in_camera.z();
    return {S(fx) * p_in_camera.x() * inv_z + S(cx), S(fy) * p_in_camera.y() * inv_z + S(cy)};
  }

  // The point at depth z (metres along the optical axis) seen at pixel (u, v).
  template <typename S>
  Eigen::Matrix<S, 3, 1> unproject(S u, S v, S z) const {
    return {(u - S(cx)) * z / S(fx), (v - S(cy)) * z / S(fy), z};
  }

  // True if pixel coordinates (u, v) fall inside the image (pixel centres
  // within [-0.5, size - 0.5)).
  template <typename S>
  bool in_image(S u, S v) const {
    return u >= S(-0.5) && v >= S(-0.5) && u < S(width) - S(0.5) && v < S(height) - S(0.5);
  }

  // The same camera at an image scaled by `factor` (0.5 for one pyramid level
  // down), keeping pixel centres consistent: c' = (c + 0.5) * factor - 0.5.
  PinholeCamera scaled(double factor) const;

  Eigen::Matrix3d K() const;

  std::string to_string() const;

  friend bool operator==(const PinholeCamera&, const PinholeCamera&) = default;
};

}  // namespace objscan
