// The pinhole intrinsics as the float kernels use them (internal).
#pragma once

#include "objscan/core/camera.h"

namespace objscan::tsdf::detail {

// Copies the camera's fx, fy, cx, cy, as floats, into the same-named fields of
// a kernel's parameters.
template <class Params>
inline void set_float_intrinsics(const PinholeCamera& cam, Params& p) {
  p.fx = static_cast<float>(cam.fx);
  p.fy = static_cast<float>(cam.fy);
  p.cx = static_cast<float>(cam.cx);
  p.cy = static_cast<float>(cam.cy);
}

}  // namespace objscan::tsdf::detail
