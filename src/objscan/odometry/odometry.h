// Camera odometry by minimising eq. (1) of Choi, Zhou, Miller, Koltun, "A
// Large Dataset of Object Scans" (2016):
//
//   E(T) = E_icp(T) + lambda * E_rgbd(T)
//
// E_icp, eq. (2): point-to-plane distances of the current frame's points to
// the model's vertex / normal maps (a TSDF raycast at the reference pose),
// projective data association, gated by distance and normal angle.
// E_rgbd, eq. (3): the photometric error of the reference frame's pixels
// warped into the current frame with their depth, following Kerl, Sturm,
// Cremers, "Robust Odometry Estimation for RGB-D Cameras", ICRA 2013:
// t-distribution weights with an iteratively estimated scale, and a Gaussian
// motion prior towards the initial guess.
//
// Normalisation of eq. (1) (how lambda is "one value for every scan"): each
// term's residuals are divided by that term's residual scale sigma
// (t-distribution scale for E_rgbd, Kerl eq. (12); root mean square of the
// gated point-to-plane distances for E_icp; both floored by a sensor-noise
// sigma), so both terms are unitless sums of squared normalised residuals,
// i.e. negative log-likelihoods of unit-variance residuals. lambda is then a
// pure ratio (1 = the maximum-likelihood weighting of the two residual kinds)
// and does not depend on the scene's metric scale, the sensor's depth noise
// or the image contrast. See odometry/solver.cpp.
//
// Coarse-to-fine Gauss-Newton on image pyramids, 6x6 normal equations
// (per-row float sums added in double) with the deterministic
// parallel_reduce, so results are bit-identical for any thread count; pose
// updates on the left, T <- exp(xi) T, twist order [omega; v] (core/se3.h).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "objscan/core/camera.h"
#include "objscan/core/image.h"
#include "objscan/core/se3.h"
#include "objscan/odometry/pyramid.h"

namespace objscan::odometry {

// Which objective to minimise.
enum class Method {
  kHybrid,  // eq. (1): E_icp + lambda E_rgbd
  kIcp,     // E_icp only, eq. (2)
  kRgbd,    // E_rgbd only, eq. (3)
};
// Why estimate_motion stopped.
enum class StopReason {
  kConverged,              // the update norm fell below the threshold at the finest level
  kMaxIterations,          // the finest level ran out of iterations first
  kTooFewCorrespondences,  // the finest level had fewer than min_correspondences pairs / pixels
  kNumericalFailure,       // the normal equations could not be solved (non-finite / singular)
};
const char* to_string(Method method);
const char* to_string(StopReason reason);
// "hybrid" | "icp" | "rgbd"; throws InvalidArgument otherwise.
Method parse_method(const std::string& name);

struct OdometryOptions {
  Method method = Method::kHybrid;  // which objective, see Method
  // Weight of the (normalised) E_rgbd in eq. (1), one value for every scan:
  // both terms are unitless (see the comment at the top); 1 = maximum
  // likelihood, a unit-variance photometric residual counts as much as a
  // unit-variance point-to-plane residual.
  double lambda_rgbd = 1.0;
  int num_levels = 4;  // pyramid levels, level 0 = full resolution, level l = 2^-l
  // Gauss-Newton iterations per level, finest first (size == num_levels).
  // On 7-Scenes redkitchen {4, 4, 6, 8} gives the ATE of {4, 6, 8, 10}
  // (34.0 mm both) for fewer passes over the 320x240 level.
  std::vector<int> iterations = {4, 4, 6, 8};
  int icp_finest_level = 1;   // ICP points come from this level and coarser (finer levels reuse it)
  int rgbd_finest_level = 1;  // photometric pixels from this level and coarser
  // At each term's finest level use only the pixels with x + y even (a
  // checkerboard, half of them): about half the cost of the most expensive
  // iterations, for little accuracy (the information lost is mostly redundant).
  bool finest_checkerboard = true;
  double depth_min_m = 0.1;   // depth outside [depth_min_m, depth_max_m] is ignored
  double depth_max_m = 3.0;
  // Depth pyramid: a 2x2 block averages only samples within this relative
  // depth difference of its nearest sample (no mixing across discontinuities).
  double depth_discontinuity_ratio = 0.05;
  double icp_max_distance_m = 0.08;       // projective association: reject farther pairs
  double icp_max_normal_angle_deg = 30.0;  // reject pairs whose normals differ more
  double icp_min_sigma_m = 0.0015;         // floor of the ICP residual scale (sensor noise)
  double rgbd_max_depth_diff_m = 0.07;     // photometric: reject warped pixels with inconsistent depth
  // Photometric: skip reference pixels with |grad I| (per pixel of the level)
  // below this, ~2 grey levels: their Jacobian is ~0, they carry no
  // information but cost a warp each and pull the scale estimate down.
  double rgbd_min_gradient = 0.008;
  double rgbd_min_sigma = 0.004;           // floor of the photometric scale (intensity units, [0, 1])
  double t_dof = 5.0;                      // degrees of freedom nu of the t-distribution (Kerl 2013)
  int t_scale_iterations = 5;              // max fixed-point steps of Kerl eq. (12) at a level's start
  double rgbd_inlier_sigmas = 3.0;         // photometric inlier: |r| <= this times the scale
  // Gaussian motion prior towards the initial guess (Kerl 2013 sec. IV-C),
  // standard deviations of the twist between the estimate and the guess;
  // 0 disables the prior.
  double prior_rotation_sigma_rad = 0.1;
  double prior_translation_sigma_m = 0.1;
  // Stop a level when |xi_rot| / 1 rad + |xi_trans| / 1 m falls below this
  // times 2^level (0.001 deg and 0.02 mm at level 0).
  double convergence_eps = 2e-5;
  int min_correspondences = 100;  // fewer pairs / pixels at a level: skip it (finest: stop)
  // The system is degenerate when the smallest eigenvalue of the normalised
  // information matrix (mean eigenvalue 1, translation scaled by the mean
  // depth) is below this.
  double degenerate_eigenvalue = 1e-3;

  // Throws InvalidArgument naming the first unusable field.
  void check() const;
};

// One frame prepared for odometry: per pyramid level, depth, intensity and
// its gradients, vertex and normal maps, and the level's camera (pyramid.h).
// prepare_frame reuses the buffers of `out`.
struct PreparedFrame {
  std::vector<PyramidLevel> pyramid;  // level 0 = full resolution
  ImageF scratch;                     // working buffer of prepare_frame

  PinholeCamera camera(int level) const { return pyramid[static_cast<std::size_t>(level)].camera; }
  int levels() const { return static_cast<int>(pyramid.size()); }
  const PyramidLevel& level(int l) const { return pyramid[static_cast<std::size_t>(l)]; }
};

// Builds the pyramids of one frame. depth_m and intensity must be camera's
// size (throws InvalidArgument otherwise); depth outside the options' range
// or non-finite is invalid.
void prepare_frame(const ImageF& depth_m, const ImageF& intensity, const PinholeCamera& camera,
                   const OdometryOptions& options, PreparedFrame& out);

// The model the ICP term aligns against: a raycast of the TSDF at the
// reference pose, in the reference camera's frame (tsdf::RaycastMaps
// vertex_in_camera / normal_in_camera), at `camera`'s resolution (the
// frame's or a lower one, e.g. half). Non-owning.
struct ModelMaps {
  const Image<Eigen::Vector3f>* vertex_in_camera = nullptr;  // zero vector = no surface
  const Image<Eigen::Vector3f>* normal_in_camera = nullptr;
  PinholeCamera camera;
  // The raycast's camera from the reference camera, where the model was
  // raycast elsewhere (e.g. at the predicted pose after a gap); identity:
  // at the reference pose.
  Pose model_from_ref = Pose::Identity();
};

// How much of the frame a term explained, at the finest level it used.
struct TermStats {
  int correspondences = 0;    // valid pairs (ICP: points that found a model surface; RGBD: pixels warped inside)
  int inliers = 0;            // pairs within the gates (ICP) / within rgbd_inlier_sigmas (RGBD)
  double inlier_ratio = 0.0;  // inliers / usable pixels (ICP: current frame's; RGBD: reference's)
  double rmse = 0.0;          // of the inliers; ICP: metres; RGBD: intensity units
  double sigma = 0.0;         // the residual scale used to normalise the term
  int valid = 0;              // pixels with valid depth
  int usable = 0;             // of those, what the term can use (ICP: with a normal; RGBD: with a gradient)
  int agreeing = 0;           // ICP: correspondences within the sensor's noise of the model (icp_agrees)
};

struct OdometryResult {
  Pose ref_from_cur = Pose::Identity();  // maps current-camera points into the reference camera; rotation kept on SO(3)
  Matrix6d information = Matrix6d::Zero();  // J^T W J of the normalised data terms at the solution, [omega; v]
  TermStats icp, rgbd;
  int iterations = 0;  // total over levels
  StopReason stop = StopReason::kConverged;
  double min_eigenvalue = 0.0;  // of the normalised information matrix (see degenerate_eigenvalue)
  bool degenerate = false;      // min_eigenvalue below options.degenerate_eigenvalue
};

// Scratch buffers of estimate_motion; pass the same one every frame to avoid
// per-frame allocation.
struct OdometryWorkspace {
  std::vector<float> rgbd_residuals;  // per reference pixel: the photometric residual (scale estimate)
};

// Minimises eq. (1) over ref_from_cur, coarse to fine, starting from
// initial_ref_from_cur (the tracker's constant-velocity guess). ICP term:
// current frame's points vs `model` (null: vs the reference frame's own
// vertex / normal maps, frame-to-frame). RGBD term: the reference frame's
// pixels warped into the current frame. Deterministic for a given input
// (and thread count). Throws InvalidArgument for bad options or frames
// prepared with a different number of levels.
OdometryResult estimate_motion(const PreparedFrame& current, const PreparedFrame& reference,
                               const ModelMaps* model, const Pose& initial_ref_from_cur,
                               const OdometryOptions& options);
OdometryResult estimate_motion(const PreparedFrame& current, const PreparedFrame& reference,
                               const ModelMaps* model, const Pose& initial_ref_from_cur,
                               const OdometryOptions& options, OdometryWorkspace& workspace);

}  // namespace objscan::odometry
