#include "objscan/tracking/validation.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "objscan/core/error.h"

namespace objscan::tracking {

const char* to_string(LossReason reason) {
  switch (reason) {
    case LossReason::kNone: return "none";
    case LossReason::kNoDepth: return "too little valid depth";
    case LossReason::kOdometryFailed: return "odometry failed";
    case LossReason::kTooFewInliers: return "too few inliers";
    case LossReason::kPoorFit: return "poor fit to the model";
    case LossReason::kResidualTooHigh: return "residual too high";
    case LossReason::kDegenerate: return "degenerate system";
    case LossReason::kImpossibleMotion: return "impossible motion";
  }
  return "?";
}

void ValidationOptions::check() const {
  const auto unit = [](double v) { return std::isfinite(v) && v >= 0.0 && v <= 1.0; };
  require(unit(min_inlier_ratio), "validation min_inlier_ratio must be in [0, 1], got {}", min_inlier_ratio);
  require(min_inliers >= 0, "validation min_inliers must be >= 0, got {}", min_inliers);
  require(unit(min_agreement), "validation min_agreement must be in [0, 1], got {}", min_agreement);
  require(std::isfinite(max_icp_rmse_m) && max_icp_rmse_m > 0.0, "validation max_icp_rmse_m must be > 0, got {}",
          max_icp_rmse_m);
  require(std::isfinite(max_rgbd_rmse) && max_rgbd_rmse > 0.0, "validation max_rgbd_rmse must be > 0, got {}",
          max_rgbd_rmse);
  require(std::isfinite(max_speed_m_per_s) && max_speed_m_per_s > 0.0,
          "validation max_speed_m_per_s must be > 0, got {}", max_speed_m_per_s);
  require(std::isfinite(max_rotation_deg_per_s) && max_rotation_deg_per_s > 0.0,
          "validation max_rotation_deg_per_s must be > 0, got {}", max_rotation_deg_per_s);
  require(std::isfinite(max_rmse_growth) && max_rmse_growth >= 1.0,
          "validation max_rmse_growth must be >= 1, got {}", max_rmse_growth);
  require(std::isfinite(max_rgbd_rmse_growth) && max_rgbd_rmse_growth >= 1.0,
          "validation max_rgbd_rmse_growth must be >= 1, got {}", max_rgbd_rmse_growth);
  require(unit(max_agreement_drop), "validation max_agreement_drop must be in [0, 1], got {}", max_agreement_drop);
  require(unit(max_rgbd_inlier_drop), "validation max_rgbd_inlier_drop must be in [0, 1], got {}",
          max_rgbd_inlier_drop);
  require(min_history >= 1 && min_history <= static_cast<int>(ValidationHistory::kWindow),
          "validation min_history must be in [1, {}], got {}", ValidationHistory::kWindow, min_history);
}

double icp_agreement(const odometry::OdometryResult& r) {
  return r.icp.correspondences > 0 ? double(r.icp.agreeing) / r.icp.correspondences : 0.0;
}

void ValidationHistory::add(const odometry::OdometryResult& r, double elapsed_s) {
  const std::size_t slot = count_ % kWindow;
  icp_rmse_[slot] = r.icp.rmse;
  rgbd_rmse_[slot] = r.rgbd.rmse;
  agreement_[slot] = icp_agreement(r);
  rgbd_ratio_[slot] = r.rgbd.inlier_ratio;
  interval_s_[slot] = elapsed_s;
  ++count_;
}

namespace {

double median_of(const std::array<double, ValidationHistory::kWindow>& values, std::size_t n) {
  if (n == 0) return 0.0;
  std::array<double, ValidationHistory::kWindow> v = values;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(n / 2);
  std::nth_element(v.begin(), mid, v.begin() + static_cast<std::ptrdiff_t>(n));
  return *mid;
}

Verdict fail(LossReason r, std::string detail) { return {r, std::move(detail)}; }

// How much of the frame the estimate explains (ValidationOptions::min_inlier_ratio).
Verdict check_explained(const odometry::OdometryResult& r, odometry::Method method, const ValidationOptions& o) {
  using odometry::Method;
  const odometry::TermStats& icp = r.icp;
  const odometry::TermStats& rgbd = r.rgbd;
  const bool use_icp = method != Method::kRgbd, use_rgbd = method != Method::kIcp;
  const bool icp_ok = use_icp && icp.inliers >= o.min_inliers && icp.inlier_ratio >= o.min_inlier_ratio;
  const bool rgbd_ok = use_rgbd && rgbd.inliers >= o.min_inliers && rgbd.inlier_ratio >= o.min_inlier_ratio;
  // Hybrid: the photometric term's support counts where the geometry's is
  // short, but ICP must still have its minimum of points to be judged by.
  if (icp_ok || (rgbd_ok && (method == Method::kRgbd || icp.inliers >= o.min_inliers))) return {};
  const odometry::TermStats& t = method == Method::kRgbd ? rgbd : icp;
  std::string what = fmt::format("{} {} inliers ({:.0f}% of the usable pixels", method == Method::kRgbd ? "photometric" : "ICP",
                                 t.inliers, 100.0 * t.inlier_ratio);
  if (method == Method::kHybrid) what += fmt::format(", photometric {:.0f}%", 100.0 * rgbd.inlier_ratio);
  return fail(LossReason::kTooFewInliers, what + fmt::format("; need {:.0f}% and {})", 100.0 * o.min_inlier_ratio,
                                                             o.min_inliers));
}

// Agreement and residuals, absolute and against the scan's recent frames.
Verdict check_agreement(const odometry::OdometryResult& r, odometry::Method method, double elapsed_s,
                        const ValidationOptions& o, const ValidationHistory* h) {
  using odometry::Method;
  const bool use_icp = method != Method::kRgbd;
  const bool use_rgbd = method == Method::kRgbd || (method == Method::kHybrid && r.rgbd.inliers >= o.min_inliers);
  const bool relative = h && h->size() >= static_cast<std::size_t>(o.min_history);
  if (use_icp) {
    const double agreement = icp_agreement(r);
    const double min_agreement =
        relative ? std::max(o.min_agreement, h->median_agreement() - o.max_agreement_drop) : o.min_agreement;
    if (agreement < min_agreement)
      return fail(LossReason::kPoorFit, fmt::format("{:.0f}% of the ICP points that see the model agree with it "
                                                    "(need {:.0f}%)", 100.0 * agreement, 100.0 * min_agreement));
    double max_rmse = o.max_icp_rmse_m;
    if (relative) max_rmse = std::min(max_rmse, o.max_rmse_growth * std::max(h->median_icp_rmse(), 1e-3));
    if (r.icp.rmse > max_rmse)
      return fail(LossReason::kResidualTooHigh,
                  fmt::format("ICP RMSE {:.1f} mm > {:.1f} mm", 1e3 * r.icp.rmse, 1e3 * max_rmse));
  }
  if (use_rgbd) {
    double max_rmse = o.max_rgbd_rmse;
    if (relative && h->median_rgbd_rmse() > 0.0)
      max_rmse = std::min(max_rmse, o.max_rgbd_rmse_growth * std::max(h->median_rgbd_rmse(), 0.004));
    if (r.rgbd.rmse > max_rmse)
      return fail(LossReason::kResidualTooHigh, fmt::format("photometric RMSE {:.3f} > {:.3f}", r.rgbd.rmse, max_rmse));
    const bool consecutive = relative && elapsed_s <= 1.5 * h->median_interval_s();
    const double min_ratio = consecutive ? (1.0 - o.max_rgbd_inlier_drop) * h->median_rgbd_inlier_ratio() : 0.0;
    if (r.rgbd.inlier_ratio < min_ratio)
      return fail(LossReason::kPoorFit,
                  fmt::format("photometric inliers {:.0f}% of the usable pixels (recent median "
                              "{:.0f}%, need {:.0f}%)",
                              100.0 * r.rgbd.inlier_ratio, 100.0 * h->median_rgbd_inlier_ratio(), 100.0 * min_ratio));
  }
  return {};
}

}  // namespace

double ValidationHistory::median_icp_rmse() const { return median_of(icp_rmse_, size()); }
double ValidationHistory::median_rgbd_rmse() const { return median_of(rgbd_rmse_, size()); }
double ValidationHistory::median_agreement() const { return median_of(agreement_, size()); }
double ValidationHistory::median_rgbd_inlier_ratio() const { return median_of(rgbd_ratio_, size()); }
double ValidationHistory::median_interval_s() const { return median_of(interval_s_, size()); }

Verdict validate(const odometry::OdometryResult& r, odometry::Method method, double elapsed_s,
                 const ValidationOptions& o, const ValidationHistory* history) {
  using odometry::StopReason;
  if (r.stop == StopReason::kTooFewCorrespondences || r.stop == StopReason::kNumericalFailure)
    return fail(LossReason::kOdometryFailed, fmt::format("odometry stopped: {}", odometry::to_string(r.stop)));
  if (Verdict v = check_explained(r, method, o); !v.ok()) return v;
  if (Verdict v = check_agreement(r, method, elapsed_s, o, history); !v.ok()) return v;
  if (o.reject_degenerate && r.degenerate)
    return fail(LossReason::kDegenerate, fmt::format("smallest eigenvalue {:.3g}", r.min_eigenvalue));
  const double dt = std::max(elapsed_s, 0.0);
  const double t = r.ref_from_cur.translation().norm();
  const double a_deg = rotation_angle(r.ref_from_cur) * 180.0 / std::numbers::pi;
  if (t > o.max_speed_m_per_s * dt || a_deg > o.max_rotation_deg_per_s * dt)
    return fail(LossReason::kImpossibleMotion,
                fmt::format("{:.1f} cm and {:.1f} deg in {:.3f} s (limits {:.2f} m/s, {:.0f} deg/s)", 1e2 * t, a_deg, dt,
                            o.max_speed_m_per_s, o.max_rotation_deg_per_s));
  return {};
}

}  // namespace objscan::tracking
