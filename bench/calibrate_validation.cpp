// calibrate_validation: the confusion table of tracking::validate (issue 19).
//
// Labelled estimates from scans with ground truth: for every stride-th frame
// the tracker's own step is repeated with the model it would have had if
// every earlier frame had been fused at its true pose (the TSDF raycast near
// the previous frame's depth, at the previous true pose, as Tracker::accept
// does), once from the natural guess (the previous true step, the constant-
// velocity guess of a tracker that tracked so far) and from `--guesses`
// guesses 3-25 degrees and 5-35 cm off the truth (a deterministic draw per
// frame), each validated as the tracker validates it (with the history of
// the frame's correct natural estimates). An estimate is correct when its
// step is within 1 cm and 1 degree of the true step, wrong beyond 3 cm or
// 3 degrees (in between: not counted). The table: per scan, correct
// estimates rejected (and why) and wrong ones accepted (and the worst).
// Scans without ground truth, and those named track:SCAN (real scans, whose
// ground truth is itself not exact: 7-Scenes' came from KinectFusion, and a
// model fused at it disagrees with 6% of its frames), are tracked by the
// Tracker itself and every frame it rejects counted as a correct one
// rejected (on real scans that the peer tracks, a rejection is a false
// alarm; frames.csv of `objscan reconstruct` shows why).
//
//   calibrate_validation [track:]SCAN[@STRIDE]... [--guesses 6] [--set field=value]... [--json]
//
// --set overrides a ValidationOptions field (min_inlier_ratio, min_inliers,
// min_agreement, max_icp_rmse_m, max_rgbd_rmse, max_speed_m_per_s,
// max_rotation_deg_per_s, max_rmse_growth, max_rgbd_rmse_growth,
// max_agreement_drop, max_rgbd_inlier_drop, min_history), to see what a
// change would do.
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "objscan/core/error.h"
#include "objscan/io/frame_source.h"
#include "objscan/odometry/odometry.h"
#include "objscan/pipeline/reconstruct.h"
#include "objscan/tracking/color_registration.h"
#include "objscan/tracking/preprocess.h"
#include "objscan/tracking/tracker.h"
#include "objscan/tracking/validation.h"
#include "objscan/tsdf/volume.h"

namespace objscan {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Counts {
  int correct = 0, correct_rejected = 0, wrong = 0, wrong_accepted = 0, frames = 0;
  std::map<std::string, int> rejected_why;  // reasons correct estimates were rejected for
  double worst_accepted_cm = 0.0, worst_accepted_deg = 0.0;

  void add(const Counts& o) {
    correct += o.correct;
    correct_rejected += o.correct_rejected;
    wrong += o.wrong;
    wrong_accepted += o.wrong_accepted;
    frames += o.frames;
    for (const auto& [why, n] : o.rejected_why) rejected_why[why] += n;
    worst_accepted_cm = std::max(worst_accepted_cm, o.worst_accepted_cm);
    worst_accepted_deg = std::max(worst_accepted_deg, o.worst_accepted_deg);
  }
};

// A guess `rng` draws 3-25 degrees and 5-35 cm off `truth` (about random axes).
Pose perturbed(const Pose& truth, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Vector3d axis = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
  const Eigen::Vector3d dir = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
  // A third rotate only, a third translate only, a third both.
  const int kind = static_cast<int>(3.0 * u(rng)) % 3;
  const double angle = kind == 1 ? 0.0 : (3.0 + 22.0 * u(rng)) * kDeg;
  const double dist = kind == 0 ? 0.0 : 0.05 + 0.30 * u(rng);
  Pose d = Pose::Identity();
  d.linear() = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
  d.translation() = dist * dir;
  return d * truth;
}

struct Options {
  tracking::TrackerOptions tracker;
  int guesses = 6;
  std::uint64_t seed = 1;
  std::FILE* dump = nullptr;  // --dump: one CSV row per estimate
  std::string scan;           // the scan's name, for the dump
};

constexpr const char* kDumpHeader =
    "scan,frame,guess,label,err_cm,err_deg,verdict,dt_s,step_cm,step_deg,icp_inliers,icp_ratio,agreement,"
    "icp_rmse_mm,rgbd_inliers,rgbd_ratio,rgbd_rmse,rgbd_usable,min_eig,hist_icp_rmse_mm,hist_rgbd_rmse,"
    "hist_agreement,hist_rgbd_ratio,rgbd_warped\n";

// The signals of one estimate and the history it was judged against (--dump).
void dump_row(const Options& o, std::int64_t frame, int guess, const char* label, double e_cm, double e_deg,
              const tracking::Verdict& v, double dt, const odometry::OdometryResult& r,
              const tracking::ValidationHistory& h) {
  if (!o.dump) return;
  fmt::print(o.dump,
             "{},{},{},{},{:.3f},{:.3f},{},{:.4f},{:.3f},{:.3f},{},{:.4f},{:.4f},{:.3f},{},{:.4f},{:.5f},{},{:.5f},"
             "{:.3f},{:.5f},{:.4f},{:.4f},{}\n",
             o.scan, frame, guess, label, e_cm, e_deg, v.ok() ? "ok" : tracking::to_string(v.reason), dt,
             100.0 * r.ref_from_cur.translation().norm(), rotation_angle(r.ref_from_cur) / kDeg, r.icp.inliers,
             r.icp.inlier_ratio, tracking::icp_agreement(r), 1e3 * r.icp.rmse, r.rgbd.inliers, r.rgbd.inlier_ratio,
             r.rgbd.rmse, r.rgbd.usable, r.min_eigenvalue, 1e3 * h.median_icp_rmse(), h.median_rgbd_rmse(),
             h.median_agreement(), h.median_rgbd_inlier_ratio(), r.rgbd.correspondences);
}

// Labels and validates the estimates of one scan with ground truth.
Counts calibrate_with_truth(io::FrameSource& src, const Options& o) {
  const tracking::TrackerOptions& t = o.tracker;
  const PinholeCamera camera = src.camera();
  const PinholeCamera model_camera = camera.scaled(t.model_scale);
  tsdf::TsdfVolume volume(t.tsdf);
  tsdf::RaycastOptions ro;
  ro.depth_min_m = t.tsdf.depth_min_m;
  ro.depth_max_m = t.tsdf.depth_max_m;
  ro.compute_colors = false;
  tracking::PreprocessedFrame pre;
  odometry::PreparedFrame cur, ref;
  odometry::OdometryWorkspace ws;
  tsdf::RaycastMaps model;
  tracking::ValidationHistory history;
  Counts c;
  RgbdFrame frame;
  std::optional<Pose> world_from_ref, prev_step;
  std::int64_t ref_index = 0;
  double ref_time = 0.0;
  while (src.next(frame) == io::FrameStatus::kOk) {
    require(frame.world_from_camera_gt.has_value(), "frame {} has no ground truth", frame.index);
    const Pose world_from_cur = *frame.world_from_camera_gt;
    tracking::preprocess(frame, camera, t.preprocess, pre);
    odometry::prepare_frame(pre.depth_filtered_m, pre.intensity, camera, t.odometry, cur);
    if (world_from_ref) {
      ++c.frames;
      const Pose truth = world_from_ref->inverse() * world_from_cur;
      const double dt = tracking::seconds_between(t, ref_index, ref_time, frame.index, frame.timestamp_s);
      const odometry::ModelMaps maps{&model.vertex_in_camera, &model.normal_in_camera, model_camera};
      std::mt19937_64 rng(o.seed * 1000003u + static_cast<std::uint64_t>(frame.index));
      std::optional<odometry::OdometryResult> natural_ok;  // the tracker would accept and remember it
      for (int g = 0; g <= o.guesses; ++g) {
        const Pose guess = g == 0 ? prev_step.value_or(Pose::Identity()) : perturbed(truth, rng);
        const odometry::OdometryResult r = odometry::estimate_motion(cur, ref, &maps, guess, t.odometry, ws);
        const double e_cm = 100.0 * translation_distance(r.ref_from_cur, truth);
        const double e_deg = rotation_distance(r.ref_from_cur, truth) / kDeg;
        const tracking::Verdict v = tracking::validate(r, t.odometry.method, dt, t.validation, &history);
        const bool correct = e_cm < 1.0 && e_deg < 1.0;
        const bool wrong = e_cm > 3.0 || e_deg > 3.0;
        dump_row(o, frame.index, g, correct ? "correct" : wrong ? "wrong" : "between", e_cm, e_deg, v, dt, r, history);
        if (correct) {
          ++c.correct;
          if (!v.ok()) {
            ++c.correct_rejected;
            ++c.rejected_why[tracking::to_string(v.reason)];
          } else if (g == 0) {
            natural_ok = r;
          }
        } else if (wrong) {
          ++c.wrong;
          if (v.ok()) {
            ++c.wrong_accepted;
            c.worst_accepted_cm = std::max(c.worst_accepted_cm, e_cm);
            c.worst_accepted_deg = std::max(c.worst_accepted_deg, e_deg);
          }
        }
      }
      if (natural_ok) history.add(*natural_ok, dt);
      prev_step = truth;
    }
    volume.integrate(frame, camera, world_from_cur);
    volume.raycast_near(model_camera, world_from_cur, frame.depth_m, camera, model, ro);
    std::swap(cur, ref);
    world_from_ref = world_from_cur;
    ref_index = frame.index;
    ref_time = frame.timestamp_s;
  }
  return c;
}

// Scans without ground truth: the Tracker's rejections.
Counts track_without_truth(io::FrameSource& src, const Options& o) {
  tracking::Tracker tracker(src.camera(), o.tracker);
  Counts c;
  RgbdFrame frame;
  while (src.next(frame) == io::FrameStatus::kOk) {
    const tracking::ValidationHistory history = tracker.history();  // what this frame is judged against
    const tracking::FrameReport& r = tracker.track(frame);
    dump_row(o, frame.index, r.attempts, r.accepted ? "real" : "real-rejected", 0.0, 0.0, r.verdict, 0.0, r.odometry,
             history);
    ++c.frames;
    ++c.correct;
    if (!r.accepted) {
      ++c.correct_rejected;
      ++c.rejected_why[r.state == tracking::TrackState::kLost ? "lost" : tracking::to_string(r.verdict.reason)];
    }
    if (r.state == tracking::TrackState::kLost) break;
  }
  return c;
}

void set_field(tracking::ValidationOptions& v, const std::string& assignment) {
  const auto eq = assignment.find('=');
  require(eq != std::string::npos, "--set {}: expected field=value", assignment);
  const std::string key = assignment.substr(0, eq);
  const double value = std::stod(assignment.substr(eq + 1));
  const std::map<std::string, double*> fields = {
      {"min_inlier_ratio", &v.min_inlier_ratio},     {"min_agreement", &v.min_agreement},
      {"max_icp_rmse_m", &v.max_icp_rmse_m},         {"max_rgbd_rmse", &v.max_rgbd_rmse},
      {"max_speed_m_per_s", &v.max_speed_m_per_s},   {"max_rotation_deg_per_s", &v.max_rotation_deg_per_s},
      {"max_rmse_growth", &v.max_rmse_growth},       {"max_rgbd_rmse_growth", &v.max_rgbd_rmse_growth},
      {"max_agreement_drop", &v.max_agreement_drop}, {"max_rgbd_inlier_drop", &v.max_rgbd_inlier_drop}};
  if (key == "min_inliers") {
    v.min_inliers = static_cast<int>(value);
  } else if (key == "min_history") {
    v.min_history = static_cast<int>(value);
  } else {
    const auto it = fields.find(key);
    require(it != fields.end(), "--set: unknown validation field '{}'", key);
    *it->second = value;
  }
}

std::string why_text(const std::map<std::string, int>& why) {
  std::string s;
  for (const auto& [w, n] : why) s += fmt::format("{}{} {}", s.empty() ? "" : ", ", n, w);
  return s;
}

int run(int argc, char** argv) {
  CLI::App app{"confusion table of the tracker's validation on labelled estimates"};
  std::vector<std::string> scans, sets;
  Options o;
  bool json = false;
  app.add_option("scans", scans, "scans, each optionally @STRIDE (e.g. ../shared/data/7scenes-redkitchen@6)")
      ->required();
  app.add_option("--guesses", o.guesses, "perturbed guesses per frame")->capture_default_str();
  app.add_option("--seed", o.seed, "seed of the perturbations")->capture_default_str();
  app.add_option("--set", sets, "override a ValidationOptions field: field=value");
  app.add_flag("--json", json, "print JSON");
  std::string dump;
  app.add_option("--dump", dump, "write every estimate's signals and label to this CSV file");
  CLI11_PARSE(app, argc, argv);
  for (const std::string& s : sets) set_field(o.tracker.validation, s);
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> dump_file(nullptr, std::fclose);
  if (!dump.empty()) {
    dump_file.reset(std::fopen(dump.c_str(), "w"));
    require(dump_file != nullptr, "{}: cannot write", dump);
    std::fputs(kDumpHeader, dump_file.get());
    o.dump = dump_file.get();
  }
  o.tracker.check();
  nlohmann::json rows = nlohmann::json::array();
  Counts total;
  if (!json)
    fmt::print("{:48} {:>6} {:>16} {:>14}  {}\n", "scan", "frames", "correct rejected", "wrong accepted",
               "worst accepted / why correct ones were rejected");
  for (const std::string& arg : scans) {
    const bool track = arg.starts_with("track:");
    const std::string spec = track ? arg.substr(6) : arg;
    const auto at = spec.rfind('@');
    io::SourceOptions so;
    so.compute_intensity = false;
    const std::string path = at == std::string::npos ? spec : spec.substr(0, at);
    if (at != std::string::npos) so.frames.stride = std::stoll(spec.substr(at + 1));
    auto src = io::open_frame_source(path, so);
    Options so_opts = o;
    so_opts.scan = arg;
    so_opts.tracker.preprocess.color_registration = tracking::color_registration_for("auto", src->color_registered());
    // Frame times: the scan's, else (7-Scenes, Open3D layouts) frame numbers at 30 Hz.
    RgbdFrame first;
    const bool has_truth = !track && src->next(first) == io::FrameStatus::kOk && first.world_from_camera_gt.has_value();
    src->reset();
    const std::string times = pipeline::set_frame_times(so_opts.tracker, *src, 30.0);
    const Counts c = has_truth ? calibrate_with_truth(*src, so_opts) : track_without_truth(*src, so_opts);
    total.add(c);
    const std::string worst =
        c.wrong_accepted ? fmt::format("worst {:.1f} cm / {:.1f} deg", c.worst_accepted_cm, c.worst_accepted_deg) : "";
    if (json) {
      rows.push_back({{"scan", arg},
                      {"ground_truth", has_truth},
                      {"frame_times", times},
                      {"frames", c.frames},
                      {"correct", c.correct},
                      {"correct_rejected", c.correct_rejected},
                      {"wrong", c.wrong},
                      {"wrong_accepted", c.wrong_accepted},
                      {"rejected_why", c.rejected_why},
                      {"worst_accepted_cm", c.worst_accepted_cm},
                      {"worst_accepted_deg", c.worst_accepted_deg}});
    } else {
      fmt::print("{:48} {:>6} {:>7}/{:<8} {:>6}/{:<7}  {}{}{}\n", arg + (has_truth ? "" : " (tracked)"), c.frames,
                 c.correct_rejected, c.correct, c.wrong_accepted, c.wrong, worst,
                 worst.empty() || c.rejected_why.empty() ? "" : "; ", why_text(c.rejected_why));
      std::fflush(stdout);
    }
  }
  if (json) {
    fmt::print("{}\n", nlohmann::json{{"scans", rows},
                                      {"correct", total.correct},
                                      {"correct_rejected", total.correct_rejected},
                                      {"wrong", total.wrong},
                                      {"wrong_accepted", total.wrong_accepted}}
                           .dump(1));
  } else {
    fmt::print("{:48} {:>6} {:>7}/{:<8} {:>6}/{:<7}  worst {:.1f} cm / {:.1f} deg; {}\n", "total", total.frames,
               total.correct_rejected, total.correct, total.wrong_accepted, total.wrong, total.worst_accepted_cm,
               total.worst_accepted_deg, why_text(total.rejected_why));
  }
  return 0;
}

}  // namespace
}  // namespace objscan

int main(int argc, char** argv) {
  try {
    return objscan::run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "calibrate_validation: %s\n", e.what());
    return 1;
  }
}
