#include "objscan/scene/preprocess.h"

#include "objscan/core/error.h"
#include "objscan/core/parallel.h"
#include "objscan/registration/cloud_ops.h"
#include "objscan/registration/fpfh.h"
#include "objscan/registration/normals.h"

namespace objscan::scene {

PreparedCloud prepare_cloud(const PointCloud& cloud, double voxel, bool features,
                            const SceneRegistrationOptions& options) {
  PreparedCloud out;
  out.cloud = registration::voxel_downsample(cloud, voxel);
  registration::NormalOptions no;
  no.radius = options.normal_radius_factor * voxel;
  no.max_nn = options.normal_max_nn;
  no.orientation = out.cloud.has_normals() ? registration::NormalOrientation::kKeepExisting
                                           : registration::NormalOrientation::kTowardsViewpoint;
  registration::estimate_normals(out.cloud, no);
  if (features) {
    registration::FpfhOptions fo;
    fo.radius = options.fpfh_radius_factor * voxel;
    fo.max_nn = options.fpfh_max_nn;
    out.features = registration::compute_fpfh(out.cloud, fo);
  }
  return out;
}

std::vector<PreparedCloud> prepare_fragments(const std::vector<FragmentInput>& fragments, double voxel,
                                             bool features, const SceneRegistrationOptions& options) {
  for (std::size_t k = 0; k < fragments.size(); ++k) {
    fragments[k].cloud.check();
    require(!fragments[k].cloud.points.empty(), "scene registration: fragment {} has an empty cloud", k);
  }
  std::vector<PreparedCloud> out(fragments.size());
  parallel_for(0, static_cast<std::ptrdiff_t>(fragments.size()),
               [&](std::ptrdiff_t k) { out[k] = prepare_cloud(fragments[k].cloud, voxel, features, options); });
  return out;
}

}  // namespace objscan::scene
