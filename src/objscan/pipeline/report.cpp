#include "objscan/pipeline/report.h"

#include <algorithm>

namespace objscan::pipeline {

double median(std::vector<double>& v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2 == 1) return *mid;
  return 0.5 * (*mid + *std::max_element(v.begin(), mid));
}

nlohmann::json color_registration_json(const tracking::ColorRegistration& r) {
  if (!r.enabled) return "none";
  const Eigen::Vector3d& t = r.depth_to_color_m;
  return {{"fx", r.fx}, {"fy", r.fy}, {"cx", r.cx}, {"cy", r.cy}, {"depth_to_color_m", {t.x(), t.y(), t.z()}}};
}

nlohmann::json frame_selection_json(const io::FrameSelection& s) {
  const auto bound = [](const std::optional<std::int64_t>& v) { return v ? nlohmann::json(*v) : nlohmann::json(); };
  return {{"stride", s.stride}, {"first", bound(s.first)}, {"last", bound(s.last)}};
}

nlohmann::json options_json(const ReconstructOptions& options) {
  const tracking::TrackerOptions& t = options.tracker;
  const odometry::OdometryOptions& o = t.odometry;
  const tracking::ValidationOptions& v = t.validation;
  return {
      {"odometry",
       {{"method", odometry::to_string(o.method)},
        {"lambda_rgbd", o.lambda_rgbd},
        {"num_levels", o.num_levels},
        {"iterations", o.iterations},
        {"icp_finest_level", o.icp_finest_level},
        {"rgbd_finest_level", o.rgbd_finest_level},
        {"icp_max_distance_m", o.icp_max_distance_m},
        {"icp_max_normal_angle_deg", o.icp_max_normal_angle_deg},
        {"rgbd_max_depth_diff_m", o.rgbd_max_depth_diff_m},
        {"t_dof", o.t_dof},
        {"prior_rotation_sigma_rad", o.prior_rotation_sigma_rad},
        {"prior_translation_sigma_m", o.prior_translation_sigma_m},
        {"degenerate_eigenvalue", o.degenerate_eigenvalue}}},
      {"preprocess",
       {{"depth_min_m", t.preprocess.depth_min_m},
        {"depth_max_m", t.preprocess.depth_max_m},
        {"bilateral", t.preprocess.bilateral},
        {"bilateral_radius_px", t.preprocess.bilateral_radius_px},
        {"sigma_space_px", t.preprocess.sigma_space_px},
        {"sigma_range_m", t.preprocess.sigma_range_m},
        {"color_registration", color_registration_json(t.preprocess.color_registration)}}},
      {"tsdf",
       {{"voxel_size_m", t.tsdf.voxel_size_m},
        {"sdf_trunc_m", t.tsdf.sdf_trunc_m},
        {"depth_min_m", t.tsdf.depth_min_m},
        {"depth_max_m", t.tsdf.depth_max_m},
        {"point_to_plane", t.tsdf.point_to_plane}}},
      {"validation",
       {{"min_inlier_ratio", v.min_inlier_ratio},
        {"min_inliers", v.min_inliers},
        {"min_agreement", v.min_agreement},
        {"max_icp_rmse_m", v.max_icp_rmse_m},
        {"max_rgbd_rmse", v.max_rgbd_rmse},
        {"reject_degenerate", v.reject_degenerate},
        {"max_speed_m_per_s", v.max_speed_m_per_s},
        {"max_rotation_deg_per_s", v.max_rotation_deg_per_s},
        {"max_rmse_growth", v.max_rmse_growth},
        {"max_rgbd_rmse_growth", v.max_rgbd_rmse_growth},
        {"max_agreement_drop", v.max_agreement_drop},
        {"max_rgbd_inlier_drop", v.max_rgbd_inlier_drop},
        {"min_history", v.min_history}}},
      {"model_scale", t.model_scale},
      {"recovery_frames", t.recovery_frames},
      {"recovery_s", t.recovery_s},
      {"frame_rate_hz", t.frame_rate_hz},
      {"min_valid_depth", t.min_valid_depth},
      {"constant_velocity", t.constant_velocity},
      {"max_frames", options.max_frames},
      {"threads", options.threads},
      {"prefetch", options.prefetch},
      {"anchor_to_ground_truth", options.anchor_to_ground_truth},
  };
}

nlohmann::json gap_json(const tracking::Gap& g, bool resumed) {
  return {{"first", g.first_index},
          {"last", g.last_index},
          {"frames", g.frames},
          {"seconds", g.seconds},
          {"reason", tracking::to_string(g.reason)},
          {"detail", g.detail},
          {"resumed", resumed},
          {"relocalised", g.relocalised}};
}

nlohmann::json gaps_json(const ReconstructResult& r) {
  nlohmann::json gaps = nlohmann::json::array();
  for (const tracking::Gap& g : r.gaps) gaps.push_back(gap_json(g, true));
  if (r.unfinished_gap) gaps.push_back(gap_json(*r.unfinished_gap, false));
  return gaps;
}

nlohmann::json make_report(const io::FrameSource& source, const ReconstructOptions& options,
                           const ReconstructResult& r, const std::vector<Rejection>& rejections) {
  nlohmann::json loss = nullptr;
  if (r.loss)
    loss = {{"frame", r.loss->frame_index}, {"reason", tracking::to_string(r.loss->reason)}, {"detail", r.loss->detail}};
  nlohmann::json rejected = nlohmann::json::array();
  for (const Rejection& x : rejections)
    rejected.push_back({{"frame", x.frame}, {"reason", tracking::to_string(x.reason)}, {"detail", x.detail}});
  const StageMedians& m = r.medians;
  return {
      {"status", to_string(r.status)},
      {"lost_at", r.loss ? nlohmann::json(r.loss->frame_index) : nlohmann::json(nullptr)},
      {"reason", r.loss ? nlohmann::json(tracking::to_string(r.loss->reason)) : nlohmann::json(nullptr)},
      {"loss", loss},
      {"frames",
       {{"read", r.frames_read},
        {"tracked", r.frames_tracked},
        {"rejected", r.frames_rejected},
        {"unreadable", r.frames_unreadable}}},
      {"rejected_frames", rejected},
      {"gaps", gaps_json(r)},
      {"frame_times", r.frame_times},
      {"median_ms",
       {{"read_wait", m.read_ms},
        {"decode", m.decode_ms},
        {"segment", m.segment_ms},
        {"preprocess", m.preprocess_ms},
        {"prepare", m.prepare_ms},
        {"odometry", m.odometry_ms},
        {"integrate", m.integrate_ms},
        {"raycast", m.raycast_ms},
        {"frame", m.frame_ms}}},
      {"frames_per_second", r.frames_per_second},
      {"loop_s", r.loop_s},
      {"mesh",
       {{"path", r.mesh_path.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.mesh_path.filename().string())},
        {"vertices", r.mesh_vertices},
        {"triangles", r.mesh_triangles},
        {"seconds", r.mesh_s}}},
      {"blocks", r.blocks},
      {"options", options_json(options)},
      {"version", options.version},
      {"input",
       {{"path", source.path().string()},
        {"format", source.format_name()},
        {"camera", source.camera().to_string()},
        {"camera_origin", source.camera_origin()},
        {"has_ground_truth", source.has_ground_truth()},
        {"frames", frame_selection_json(source.selection())}}},
  };
}

}  // namespace objscan::pipeline
