// Per-fragment preprocessing, done once per fragment rather than once per
// pair as Open3D does: voxel downsampling, normals (radius
// normal_radius_factor x voxel) and FPFH features (radius fpfh_radius_factor
// x voxel), Open3D register_fragments.preprocess_point_cloud.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "objscan/core/geometry.h"
#include "objscan/scene/scene_registration.h"

namespace objscan::scene {

struct PreparedCloud {
  PointCloud cloud;          // downsampled, with normals
  Eigen::MatrixXf features;  // 33 x n FPFH, or empty
};

// One cloud at voxel `voxel` (normals re-estimated, oriented as the input's
// averaged normals, else towards the fragment's origin: its first camera).
PreparedCloud prepare_cloud(const PointCloud& cloud, double voxel, bool features,
                            const SceneRegistrationOptions& options);

// Fragment k's cloud: its `cloud`, or its `load`ed one (kept in `storage`);
// throws InvalidArgument naming `stage` if it is empty or inconsistent.
const PointCloud& fragment_cloud(const FragmentInput& fragment, std::size_t k, PointCloud& storage, const char* stage);

// All fragments at one voxel size, in parallel (deterministic).
std::vector<PreparedCloud> prepare_fragments(const std::vector<FragmentInput>& fragments, double voxel,
                                             bool features, const SceneRegistrationOptions& options);

}  // namespace objscan::scene
