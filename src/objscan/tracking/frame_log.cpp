#include "objscan/tracking/frame_log.h"

#include <numbers>

#include <fmt/format.h>

namespace objscan::tracking {

const std::string& frame_log_header() {
  static const std::string header =
      "index,timestamp_s,state,accepted,reason,"
      "icp_valid,icp_usable,icp_associated,icp_inliers,icp_rmse_mm,"
      "rgbd_valid,rgbd_usable,rgbd_warped,rgbd_inliers,rgbd_rmse,"
      "icp_agreeing,min_eigenvalue,iterations,stop,step_cm,step_deg\n";
  return header;
}

void append_frame_log_row(const FrameReport& r, std::string& out) {
  const odometry::OdometryResult& o = r.odometry;
  const double step_cm = 1e2 * o.ref_from_cur.translation().norm();
  const double step_deg = rotation_angle(o.ref_from_cur) * 180.0 / std::numbers::pi;
  fmt::format_to(std::back_inserter(out), "{},{:.6f},{},{},{},{},{},{},{},{:.3f},{},{},{},{},{:.5f},{},{:.4g},{},{},{:.3f},{:.3f}\n",
                 r.index, r.timestamp_s, to_string(r.state), r.accepted ? 1 : 0,
                 r.accepted ? "" : to_string(r.verdict.reason), o.icp.valid, o.icp.usable, o.icp.correspondences,
                 o.icp.inliers, 1e3 * o.icp.rmse, o.rgbd.valid, o.rgbd.usable, o.rgbd.correspondences,
                 o.rgbd.inliers, o.rgbd.rmse, o.icp.agreeing, o.min_eigenvalue, o.iterations,
                 odometry::to_string(o.stop), step_cm, step_deg);
}

}  // namespace objscan::tracking
