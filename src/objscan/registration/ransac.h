// Global registration by RANSAC over feature correspondences, as Open3D's
// registration_ransac_based_on_feature_matching (Rusu 2009 Sec. V's
// sample-consensus initial alignment with Open3D's pruning checkers).
//
// Deterministic for a seed whatever the thread count: hypotheses are drawn
// in batches from one std::mt19937_64, checked and scored in parallel, and
// the batch is then reduced in draw order with the sequential algorithm's
// rules (better = higher fitness, then lower RMSE; the iteration bound
// log(1 - confidence) / log(1 - w^n) shrinks as results improve). A
// hypothesis is scored by its inlier count alone (a source point is an
// inlier if any target point lies within the distance; scoring stops once
// the best cannot be beaten); RMSEs are computed only to break ties.
//
// Two departures from Open3D, both options: w is the inlier ratio of the
// correspondences under the best hypothesis (the textbook bound, Fischler
// and Bolles 1981), not the point fitness, which overstates it and stops
// Open3D after a few hundred draws with a pose often degrees off; and the
// best hypothesis is refined by least squares on its inlier
// correspondences (kept only if its fitness does not drop).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "objscan/core/geometry.h"
#include "objscan/registration/types.h"

namespace objscan::registration {

struct RansacOptions {
  double max_correspondence_distance = 0.075;  // inlier threshold (m), > 0 (tutorial: 1.5 voxels)
  int ransac_n = 3;                            // correspondences per hypothesis, 3 or 4
  bool mutual_filter = true;                   // keep only mutual feature matches
  double edge_length_similarity = 0.9;         // edge-length checker, in (0, 1]; 0 disables
  bool distance_check = true;                  // distance checker at max_correspondence_distance
  double normal_angle_rad = 0.0;               // normal checker threshold; 0 disables (needs normals)
  int max_iterations = 100000;                 // hypotheses drawn at most, >= 1
  double confidence = 0.999;                   // early-termination confidence, in (0, 1)
  std::uint64_t seed = 0;                      // std::mt19937_64 seed
  bool open3d_termination = false;             // w = point fitness (Open3D) instead of the correspondence inlier ratio
  int refine_iterations = 5;                   // least-squares refits on the inlier correspondences, >= 0
  int batch = 128;                             // hypotheses per parallel batch, >= 1 (no effect on the result)

  void check() const;
};

// RANSAC over given correspondences.
RegistrationResult ransac_on_correspondences(const PointCloud& source, const PointCloud& target,
                                             const std::vector<Correspondence>& corres, const RansacOptions& options);

// Matches the features (nearest neighbours, optionally mutual) and runs RANSAC.
RegistrationResult ransac_on_features(const PointCloud& source, const PointCloud& target,
                                      const Eigen::MatrixXf& source_features, const Eigen::MatrixXf& target_features,
                                      const RansacOptions& options);

}  // namespace objscan::registration
