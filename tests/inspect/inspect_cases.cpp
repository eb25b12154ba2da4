#include "inspect_cases.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "objscan/core/atomic_file.h"
#include "objscan/core/error.h"
#include "objscan/inspect/region.h"
#include "objscan/io/frame_source.h"
#include "objscan/io/ply.h"
#include "objscan/io/redwood_writer.h"
#include "objscan/io/trajectory_io.h"
#include "objscan/pipeline/reconstruct.h"
#include "objscan/synth/path.h"
#include "objscan/synth/scenes.h"
#include "objscan/synth/sequence.h"
#include "objscan/tsdf/volume.h"

namespace objscan::inspect::testing {

namespace {

// The nearest t > 0 where the ray o + t d (d unit) meets the capsule of
// segment [a, b] and radius r, if any.
std::optional<double> hit_capsule(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b, double r) {
  std::optional<double> best;
  const auto keep = [&](double t) {
    if (t > 1e-6 && (!best || t < *best)) best = t;
  };
  const auto sphere = [&](const Eigen::Vector3d& c) {
    const Eigen::Vector3d oc = o - c;
    const double bq = oc.dot(d), cq = oc.squaredNorm() - r * r, disc = bq * bq - cq;
    if (disc >= 0) keep(-bq - std::sqrt(disc));
  };
  sphere(a);
  sphere(b);
  const Eigen::Vector3d axis = (b - a).normalized();
  const double len = (b - a).norm();
  const Eigen::Vector3d oa = o - a;
  const Eigen::Vector3d dp = d - d.dot(axis) * axis, op = oa - oa.dot(axis) * axis;
  const double qa = dp.squaredNorm(), qb = 2 * dp.dot(op), qc = op.squaredNorm() - r * r;
  const double disc = qb * qb - 4 * qa * qc;
  if (qa > 1e-12 && disc >= 0) {
    const double t = (-qb - std::sqrt(disc)) / (2 * qa);
    const double s = (oa + t * d).dot(axis);
    if (s >= 0 && s <= len) keep(t);
  }
  return best;
}

// Paints the arm into a rendered frame (depth and colour), where it is nearer.
void paint_arm(RgbdFrame& f, const PinholeCamera& c, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Pose T = f.world_from_camera_gt.value();
  const Eigen::Vector3d o = T.translation();
  for (int y = 0; y < c.height; ++y)
    for (int x = 0; x < c.width; ++x) {
      const Eigen::Vector3d ray_c((x - c.cx) / c.fx, (y - c.cy) / c.fy, 1.0);
      const Eigen::Vector3d d = (T.linear() * ray_c).normalized();
      const auto t = hit_capsule(o, d, a, b, 0.04);
      if (!t) continue;
      const double z = *t / ray_c.norm();
      float& depth = f.depth_m(x, y);
      if (depth > 0 && depth <= z) continue;
      depth = static_cast<float>(z);
      f.color(x, y) = {224, 172, 140};
    }
}

}  // namespace

void write_synth_scan(const fs::path& zip, const SynthScan& s) {
  const PinholeCamera camera = PinholeCamera::primesense(s.width, s.height);
  synth::PathOptions po;
  po.frames = s.frames;
  po.seed = s.seed;
  const Trajectory path = synth::make_path(s.path, po);
  const synth::Scene scene = synth::make_scene(s.scene);
  const synth::SequenceRenderer seq(scene, path, camera,
                                    s.noise ? synth::NoiseOptions::carmine() : synth::NoiseOptions::none(), {}, s.seed);
  // The arm: from 0.9 m out and 0.8 m up, toward just above the floor beside the scene's centre.
  const Eigen::Vector3d centre(0.03, 0.05, 0.2);
  const Eigen::Vector3d arm_a = centre + Eigen::Vector3d(0.9, -0.2, 0.6),
                        arm_b = centre + Eigen::Vector3d(0.25, 0.0, -0.05);
  io::RedwoodWriter writer(zip, camera);
  RgbdFrame f;
  synth::RenderBuffers scratch;
  for (std::size_t i = 0; i < seq.size(); ++i) {
    seq.render(i, f, scratch);
    if (s.arm && i >= s.arm->first && i <= s.arm->second) paint_arm(f, camera, arm_a, arm_b);
    writer.add(f);
  }
  writer.close();
}

std::string reconstruct_into(const fs::path& scan, const fs::path& dir) {
  io::SourceOptions so;
  const auto source = io::open_frame_source(scan, so);
  pipeline::ReconstructOptions o;
  pipeline::set_frame_times(o.tracker, *source);
  // As `objscan reconstruct` (--color-camera auto): raw Kinect v1 colour (7-Scenes) registered to depth.
  o.tracker.preprocess.color_registration = pipeline::color_registration_for("auto", *source);
  const pipeline::ReconstructResult r = pipeline::reconstruct(*source, o, dir);
  return pipeline::to_string(r.status);
}

const char* to_string(Fault f) {
  switch (f) {
    case Fault::kJump:
      return "jump";
    case Fault::kDrift:
      return "drift";
    case Fault::kSwap:
      return "swap";
  }
  return "?";
}

namespace {

// A rigid motion of the world: rotation by `deg` about an axis through pivot, then a translation. Both
// point neither straight up nor sideways (a tracker's error has no preferred direction; one along the floor
// alone would leave the floor where it was): the translation along side + up/2, the axis along up + side.
Pose world_offset(double translation_m, double deg, const Eigen::Vector3d& pivot, const Eigen::Vector3d& up) {
  const Eigen::Vector3d u = up.normalized(), side = u.unitOrthogonal();
  Pose R = Pose::Identity();
  R.linear() = Eigen::AngleAxisd(deg * std::numbers::pi / 180.0, (u + side).normalized()).toRotationMatrix();
  R.translation() = pivot - R.linear() * pivot + translation_m * (side + 0.5 * u).normalized();
  return R;
}

}  // namespace

Trajectory inject(const Trajectory& t, const FaultSpec& f, const Eigen::Vector3d& pivot, const Eigen::Vector3d& up) {
  Trajectory out = t;
  const std::size_t n = t.size();
  if (n < 4) throw InvalidArgument("inject: the trajectory is too short");
  const auto at = static_cast<std::size_t>(std::clamp(f.at, 0.0, 1.0) * double(n - 1));
  switch (f.kind) {
    case Fault::kJump: {
      const Pose D = world_offset(f.translation_m, f.rotation_deg, pivot, up);
      for (std::size_t i = at; i < n; ++i) out[i].world_from_camera = D * t[i].world_from_camera;
      break;
    }
    case Fault::kDrift: {
      for (std::size_t i = at; i < n; ++i) {
        const double s = double(i - at) / double(n - 1 - at);
        out[i].world_from_camera =
            world_offset(s * f.translation_m, s * f.rotation_deg, pivot, up) * t[i].world_from_camera;
      }
      break;
    }
    case Fault::kSwap: {
      // Frames [at, at + len) take the poses of the frames half a scan away, and those theirs.
      const auto len = std::max<std::size_t>(2, static_cast<std::size_t>(f.segment * double(n)));
      const std::size_t other = (at + n / 2) % n;
      for (std::size_t k = 0; k < len; ++k) {
        const std::size_t i = (at + k) % n, j = (other + k) % n;
        out[i].world_from_camera = t[j].world_from_camera;
        out[j].world_from_camera = t[i].world_from_camera;
      }
      break;
    }
  }
  return out;
}

Eigen::Vector3d looked_at(const Trajectory& t) { return where_axes_meet(t).point; }

Eigen::Vector3d world_up(const Trajectory& t) {
  Eigen::Vector3d down = Eigen::Vector3d::Zero();
  for (const StampedPose& p : t) down += p.world_from_camera.linear().col(1);
  return -down.normalized();
}

void make_folder_with_trajectory(const fs::path& good, const fs::path& scan, const Trajectory& trajectory,
                                 const fs::path& dir, const tsdf::TsdfOptions& tsdf_options, bool fused_report) {
  fs::create_directories(dir);
  for (const char* f : {"report.json", "frames.csv"})
    if (fs::exists(good / f) && !(fused_report && std::string(f) == "frames.csv"))
      fs::copy_file(good / f, dir / f, fs::copy_options::overwrite_existing);
  if (fused_report) {
    nlohmann::json r = nlohmann::json::parse(read_file(good / "report.json"));
    const nlohmann::json keep = {{"input", r["input"]}};
    r = keep;
    r["status"] = "success";
    r["pipeline"] = "fused at known poses (inspect_cases)";
    r["frames"] = {{"read", trajectory.size()}, {"tracked", trajectory.size()}, {"rejected", 0}};
    write_file_atomic(dir / "report.json", r.dump(2));
  }
  io::write_log_trajectory(dir / "trajectory.log", trajectory);
  io::write_tum_trajectory(dir / "trajectory.txt", trajectory);
  std::map<std::int64_t, Pose> poses;
  for (const StampedPose& p : trajectory) poses[p.index] = p.world_from_camera;
  io::SourceOptions so;
  so.load_ground_truth = false;
  so.compute_intensity = false;
  const auto source = io::open_frame_source(scan, so);
  tsdf::TsdfVolume volume(tsdf_options);
  RgbdFrame f;
  while (source->next(f) != io::FrameStatus::kEnd)
    if (const auto it = poses.find(f.index); it != poses.end()) volume.integrate(f, source->camera(), it->second);
  io::write_ply(dir / "mesh.ply", volume.extract_mesh());
}

}  // namespace objscan::inspect::testing
