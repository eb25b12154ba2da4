// Registration of one fragment pair (stage 2 and 4 of Open3D's
// reconstruction system) on prepared clouds.
#pragma once

#include <cstdint>

#include "objscan/core/se3.h"
#include "objscan/scene/preprocess.h"
#include "objscan/scene/scene_registration.h"

namespace objscan::scene {

// Adjacent pair (s, s+1): ICP at one scale (voxel_size) from the odometry
// estimate init = t_from_s, always accepted (a trusted edge, as Open3D);
// with no overlap at all it keeps init with a weak identity information.
PairRegistration register_adjacent(const PreparedCloud& source, const PreparedCloud& target, const Pose& init,
                                   const SceneRegistrationOptions& options);

// Non-adjacent pair: global registration on FPFH (RANSAC or FGR) with the
// given seed, accepted by loop_closure_rejection (pair_rules.h).
PairRegistration register_loop_closure(const PreparedCloud& source, const PreparedCloud& target,
                                       std::uint64_t seed, const SceneRegistrationOptions& options);

// Stage 4: ICP over the scales (pyramids coarse to fine, one cloud per
// refine_voxel_factors entry) from init = t_from_s; information from the finest.
PairRegistration refine_pair(const std::vector<PreparedCloud>& source, const std::vector<PreparedCloud>& target,
                             const Pose& init, const SceneRegistrationOptions& options);

}  // namespace objscan::scene
