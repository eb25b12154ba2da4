// E_icp, eq. (2) of Choi et al. 2016 at one pyramid level: the current
// level's points, moved by ref_from_cur, projected into the model camera
// (projective data association, nearest pixel), gated by distance and normal
// angle, point-to-plane residuals against the model's vertex and normal.
#pragma once

#include <Eigen/Core>

#include "objscan/core/camera.h"
#include "objscan/core/image.h"
#include "objscan/core/se3.h"
#include "objscan/odometry/normal_equations.h"
#include "objscan/odometry/pyramid.h"

namespace objscan::odometry {

struct IcpModel {
  const Image<Eigen::Vector3f>* vertex = nullptr;  // model camera frame, zero = none
  const Image<Eigen::Vector3f>* normal = nullptr;
  PinholeCamera camera;                            // their size and intrinsics
  // Where the model camera is: model_from_ref maps reference-camera points
  // into it (identity: the model was raycast at the reference pose). The
  // unknown stays ref_from_cur; association and residuals are in the model
  // camera, the Jacobian in the reference frame.
  Pose model_from_ref = Pose::Identity();
};

struct IcpGates {
  float max_distance_m = 0.08f;  // |T p - q| at most this
  float min_normal_cos = 0.87f;  // (R n_p) . n_q at least this
  bool checkerboard = false;     // use only pixels with x + y even (half of them)
};

// Unweighted normal equations of the gated pairs: count = pairs used,
// associated = pairs that found a model surface, sum_r2 = sum_wr2.
NormalEquations accumulate_icp(const PyramidLevel& current, const IcpModel& model,
                               const Pose& ref_from_cur, const IcpGates& gates);

}  // namespace objscan::odometry
