#include "objscan/pipeline/reconstruct.h"

#include <chrono>

#include <fmt/format.h>
#include <vector>

#include "objscan/core/atomic_file.h"
#include "objscan/core/error.h"
#include "objscan/core/parallel.h"
#include "objscan/io/ply.h"
#include "objscan/io/trajectory_io.h"
#include "objscan/pipeline/prefetch.h"
#include "objscan/pipeline/report.h"
#include "objscan/tracking/frame_log.h"

namespace objscan::pipeline {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// Per-frame stage times, to be reduced to medians.
struct StageSamples {
  std::vector<double> read, decode, segment, preprocess, prepare, odometry, integrate, raycast, frame;

  void add_tracked(const tracking::StageTimes& t) {
    preprocess.push_back(t.preprocess_ms);
    prepare.push_back(t.prepare_ms);
    if (t.odometry_ms > 0.0) odometry.push_back(t.odometry_ms);  // not for the first frame
    integrate.push_back(t.integrate_ms);
    raycast.push_back(t.raycast_ms);
  }
  StageMedians medians() {
    return {median(read),     median(decode),    median(segment), median(preprocess), median(prepare),
            median(odometry), median(integrate), median(raycast), median(frame)};
  }
};

// Runs the tracker over the frames until the end or loss.
void track_all(io::FrameSource& source, const ReconstructOptions& options, tracking::Tracker& tracker,
               const FrameCallback& on_frame, ReconstructResult& r, StageSamples& s, std::vector<Rejection>& rej,
               std::ostream& frame_log, FrameFilter* filter) {
  FramePrefetcher frames(source, options.max_frames, options.prefetch, 3, filter);
  RgbdFrame frame;
  std::string row;
  const bool stamped = source.has_timestamps();
  for (;;) {
    const auto t0 = Clock::now();
    const FetchedFrame f = frames.next(frame);
    s.read.push_back(ms_since(t0));
    if (f.status == io::FrameStatus::kEnd) {
      s.read.pop_back();
      break;
    }
    s.decode.push_back(f.decode_ms);
    if (filter && f.status == io::FrameStatus::kOk) s.segment.push_back(f.filter_ms);
    ++r.frames_read;
    if (f.status == io::FrameStatus::kBadFrame) {
      ++r.frames_unreadable;
      continue;
    }
    if (!stamped) frame.timestamp_s = static_cast<double>(frame.index);
    if (options.anchor_to_ground_truth && tracker.trajectory().empty() && frame.world_from_camera_gt)
      tracker.set_initial_pose(*frame.world_from_camera_gt);
    const tracking::FrameReport& fr = tracker.track(frame);
    row.clear();
    tracking::append_frame_log_row(fr, row);
    frame_log << row;  // streamed: a long scan keeps no per-frame text in memory
    if (fr.accepted) {
      s.add_tracked(fr.times);
    } else {
      ++r.frames_rejected;
      rej.push_back({fr.index, fr.verdict.reason, fr.verdict.detail});
    }
    s.frame.push_back(ms_since(t0));
    if (on_frame) on_frame(fr, r.frames_read);
    if (fr.state == tracking::TrackState::kLost) break;
  }
}

// Removes a file of an earlier run that would contradict this run's outcome.
void remove_stale(const fs::path& p) {
  std::error_code ec;
  fs::remove(p, ec);
}

}  // namespace

const char* to_string(Status status) {
  switch (status) {
    case Status::kSuccess: return "success";
    case Status::kPartial: return "partial";
    case Status::kLost: return "lost";
  }
  return "?";
}

tracking::ColorRegistration color_registration_for(const std::string& text, const io::FrameSource& source) {
  std::optional<tracking::ColorRegistration> camera;
  if (const auto c = source.color_camera()) {
    camera.emplace();
    camera->enabled = true;
    camera->fx = c->fx, camera->fy = c->fy, camera->cx = c->cx, camera->cy = c->cy;
    camera->depth_to_color_m = c->depth_to_color_m;
  }
  return tracking::color_registration_for(text, source.color_registered(), camera);
}

std::string set_frame_times(tracking::TrackerOptions& t, const io::FrameSource& source, double assumed_hz) {
  if (source.has_timestamps() && t.frame_rate_hz == 0.0) return "timestamps";
  if (t.frame_rate_hz == 0.0) t.frame_rate_hz = assumed_hz;
  return fmt::format("{} {:g} Hz", source.has_timestamps() ? "stated" : "assumed", t.frame_rate_hz);
}

void ReconstructOptions::check() const {
  tracker.check();
  require(threads >= 0, "reconstruct threads must be >= 0, got {}", threads);
}

const char* mesh_file_name(bool whole) { return whole ? "mesh.ply" : "mesh.partial.ply"; }

void create_output_folder(const fs::path& outdir) {
  std::error_code ec;
  fs::create_directories(outdir, ec);
  if (!fs::is_directory(outdir)) throw_for_file<IoError>(outdir.string(), "cannot create the output folder");
}

ReconstructResult reconstruct(io::FrameSource& source, const ReconstructOptions& options, const fs::path& outdir,
                              const FrameCallback& on_frame, FrameFilter* filter) {
  options.check();
  const ThreadLimit limit(options.threads);
  create_output_folder(outdir);
  ReconstructOptions o = options;
  ReconstructResult r;
  r.frame_times = set_frame_times(o.tracker, source);
  tracking::Tracker tracker(source.camera(), o.tracker);
  StageSamples samples;
  std::vector<Rejection> rejections;
  AtomicFile frame_log(outdir / "frames.csv");
  frame_log.stream() << tracking::frame_log_header();
  const auto t_loop = Clock::now();
  track_all(source, o, tracker, on_frame, r, samples, rejections, frame_log.stream(), filter);
  r.loop_s = ms_since(t_loop) / 1e3;
  require(r.frames_read > r.frames_unreadable, "{}: no readable frame ({} unreadable)", source.path().string(),
          r.frames_unreadable);
  r.loss = tracker.loss();
  r.gaps = tracker.gaps();
  r.status = r.loss ? Status::kLost : Status::kSuccess;
  if (!r.loss && tracker.state() == tracking::TrackState::kRecovering) {
    // The scan ended while recovering: the frames since the failure are not in the model.
    r.unfinished_gap = tracker.open_gap();
    // Partial only if most of the scan is in the model.
    if (r.unfinished_gap->frames > tracker.trajectory().size()) {
      r.loss = tracker.pending_failure();
      r.loss->detail = "the scan ended before tracking recovered: " + r.loss->detail;
    }
    r.status = r.loss ? Status::kLost : Status::kPartial;
  }
  r.success = r.status != Status::kLost;
  r.trajectory = tracker.trajectory();
  r.frames_tracked = r.trajectory.size();
  r.frames_per_second = r.loop_s > 0.0 ? static_cast<double>(r.frames_read) / r.loop_s : 0.0;
  r.medians = samples.medians();
  r.blocks = tracker.volume().num_blocks();
  io::write_tum_trajectory(outdir / "trajectory.txt", r.trajectory);
  io::write_log_trajectory(outdir / "trajectory.log", r.trajectory);
  frame_log.commit();
  const fs::path mesh_path = outdir / mesh_file_name(r.success);
  remove_stale(outdir / mesh_file_name(!r.success));
  if (options.write_mesh && r.frames_tracked > 0) {
    const auto t0 = Clock::now();
    const TriangleMesh mesh = tracker.volume().extract_mesh();
    io::write_ply(mesh_path, mesh);
    r.mesh_s = ms_since(t0) / 1e3;
    r.mesh_vertices = mesh.vertices.size();
    r.mesh_triangles = mesh.triangles.size();
    r.mesh_path = mesh_path;
  } else {
    remove_stale(mesh_path);
  }
  r.report = make_report(source, o, r, rejections);
  if (filter) r.report["segmentation"] = filter->report();
  r.report.update(options.report_extra);
  write_file_atomic(outdir / "report.json", r.report.dump(2) + "\n");
  return r;
}

}  // namespace objscan::pipeline
