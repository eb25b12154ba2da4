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

const PointCloud& fragment_cloud(const FragmentInput& fragment, std::size_t k, PointCloud& storage, const char* stage) {
  const PointCloud* cloud = &fragment.cloud;
  if (fragment.load) cloud = &(storage = fragment.load());
  cloud->check();
  require(!cloud->points.empty(), "{}: fragment {} has an empty cloud", stage, k);
  return *cloud;
}

std::vector<PreparedCloud> prepare_fragments(const std::vector<FragmentInput>& fragments, double voxel, bool features,
                                             const SceneRegistrationOptions& options) {
  std::vector<PreparedCloud> out(fragments.size());
  parallel_for(0, static_cast<std::ptrdiff_t>(fragments.size()), [&](std::ptrdiff_t k) {
    PointCloud loaded;
    const PointCloud& cloud = fragment_cloud(fragments[k], k, loaded, "scene registration");
    out[k] = prepare_cloud(cloud, voxel, features, options);
  });
  return out;
}

}  // namespace objscan::scene
