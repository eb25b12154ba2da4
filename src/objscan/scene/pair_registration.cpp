#include "objscan/scene/pair_registration.h"

#include <cassert>

#include "objscan/registration/evaluate.h"
#include "objscan/registration/fgr.h"
#include "objscan/registration/icp.h"
#include "objscan/registration/ransac.h"
#include "objscan/scene/pair_rules.h"

namespace objscan::scene {

namespace {

using registration::IcpMethod;

// Coloured ICP needs colours on both clouds; point-to-plane otherwise.
IcpMethod effective_method(const PointCloud& s, const PointCloud& t, IcpMethod wanted) {
  if (wanted == IcpMethod::kColored && !(s.has_colors() && t.has_colors())) return IcpMethod::kPointToPlane;
  return wanted;
}

const char* method_name(IcpMethod m) {
  return m == IcpMethod::kColored ? "colored-icp" : m == IcpMethod::kPointToPoint ? "point-to-point-icp" : "icp";
}

// Open3D refine_registration.multiscale_icp: coloured ICP matches within
// the scale's voxel, the other methods within distance_factor x voxel_size.
registration::IcpOptions icp_options(IcpMethod m, double scale_voxel, int iterations,
                                     const SceneRegistrationOptions& o) {
  registration::IcpOptions io;
  io.method = m;
  io.max_correspondence_distance = m == IcpMethod::kColored ? scale_voxel : o.distance_factor * o.voxel_size;
  io.max_iterations = iterations;
  return io;
}

}  // namespace

PairRegistration register_adjacent(const PreparedCloud& source, const PreparedCloud& target, const Pose& init,
                                   const SceneRegistrationOptions& options) {
  PairRegistration p;
  p.adjacent = true;
  p.accepted = true;
  const IcpMethod m = effective_method(source.cloud, target.cloud, options.icp_method);
  p.method = method_name(m);
  p.result = registration::icp(source.cloud, target.cloud, init,
                               icp_options(m, options.voxel_size, options.adjacent_icp_iterations, options));
  const double dist = options.distance_factor * options.voxel_size;
  p.information = registration::information_matrix(source.cloud, target.cloud, p.result.target_from_source, dist);
  if (p.result.inliers == 0 || p.information(5, 5) <= 0.0) {
    // No overlap: keep the odometry, weakly (mu scales with the mean
    // information(5, 5), so the edge barely resists a loop closure).
    p.method = "odometry";
    p.result = registration::evaluate_registration(source.cloud, target.cloud, init, dist);
    p.result.target_from_source = init;
    p.information = Matrix6d::Identity();
  }
  return p;
}

PairRegistration register_loop_closure(const PreparedCloud& source, const PreparedCloud& target,
                                       std::uint64_t seed, const SceneRegistrationOptions& options) {
  assert(source.features.cols() == static_cast<Eigen::Index>(source.cloud.points.size()));
  PairRegistration p;
  const double dist = options.distance_factor * options.voxel_size;
  if (options.global_method == GlobalMethod::kFgr) {
    registration::FgrOptions fo;
    fo.max_correspondence_distance = dist;
    fo.seed = seed;
    p.method = "fgr";
    p.result = registration::fgr_on_features(source.cloud, target.cloud, source.features, target.features, fo);
  } else {
    registration::RansacOptions ro;
    ro.max_correspondence_distance = dist;
    ro.ransac_n = options.ransac_n;
    ro.mutual_filter = options.ransac_mutual_filter;
    ro.edge_length_similarity = options.ransac_edge_length_similarity;
    ro.max_iterations = options.ransac_max_iterations;
    ro.confidence = options.ransac_confidence;
    ro.seed = seed;
    p.method = "ransac";
    p.result = registration::ransac_on_features(source.cloud, target.cloud, source.features, target.features, ro);
  }
  if (options.loop_icp_iterations > 0 && p.result.inliers > 0) {
    // objscan: the global result polished by ICP as an adjacent pair, so that the
    // test and the edge see a converged alignment (Open3D waits for stage 4).
    const IcpMethod m = effective_method(source.cloud, target.cloud, options.icp_method);
    const registration::IcpOptions io = icp_options(m, options.voxel_size, options.loop_icp_iterations, options);
    const int draws = p.result.iterations;
    p.result = registration::icp(source.cloud, target.cloud, p.result.target_from_source, io);
    p.result.iterations = draws;
    p.method += "+icp";
  }
  p.information = registration::information_matrix(source.cloud, target.cloud, p.result.target_from_source, dist);
  const double ratio = information_ratio(p.information, source.cloud.points.size(), target.cloud.points.size());
  p.rejected_because = loop_closure_rejection(p.result, ratio, options.min_information_ratio, options.min_loop_fitness);
  p.accepted = p.rejected_because.empty();
  return p;
}

PairRegistration refine_pair(const std::vector<PreparedCloud>& source, const std::vector<PreparedCloud>& target,
                             const Pose& init, const SceneRegistrationOptions& options) {
  assert(source.size() == options.refine_voxel_factors.size() && target.size() == source.size());
  PairRegistration p;
  p.accepted = true;
  const IcpMethod m = effective_method(source.back().cloud, target.back().cloud, options.icp_method);
  p.method = method_name(m);
  p.result.target_from_source = init;
  for (std::size_t k = 0; k < source.size(); ++k) {
    const double voxel = options.voxel_size * options.refine_voxel_factors[k];
    p.result = registration::icp(source[k].cloud, target[k].cloud, p.result.target_from_source,
                                 icp_options(m, voxel, options.refine_iterations[k], options));
  }
  const double finest = options.voxel_size * options.refine_voxel_factors.back();
  p.information = registration::information_matrix(source.back().cloud, target.back().cloud,
                                                   p.result.target_from_source, options.distance_factor * finest);
  return p;
}

}  // namespace objscan::scene
