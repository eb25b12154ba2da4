// Correspondences from features: nearest neighbours in feature space (as
// Open3D's RegistrationRANSACBasedOnFeatureMatching and FGR's AdvancedMatching).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "objscan/registration/types.h"

namespace objscan::registration {

// For every source column (33-row FPFH) its nearest target column (exact
// k-d tree search in the principal axes of the two sets; of equally near
// columns the lowest index). With mutual, only
// pairs that are each other's nearest neighbour; if fewer than min_mutual
// survive, the one-way set is returned (Open3D's fallback).
std::vector<Correspondence> match_features(const Eigen::MatrixXf& source_features,
                                           const Eigen::MatrixXf& target_features, bool mutual,
                                           std::size_t min_mutual = 0);

}  // namespace objscan::registration
