// The 10-minute scan of issue 24: a scan played --minutes long at 30
// frames/s (18,000 frames for 10 minutes) by looping a recorded one (e.g.
// `objscan synth` 's orbit: 600 frames, 20 s, the camera's height and
// distance changing; 10 minutes of frames would be a 10 GB zip, and
// rendering them in process is slower than the pipeline), timestamps and
// indices running on, reconstructed by the fast or the hifi pipeline while
// the process's resident memory is sampled. The model's memory should grow
// with the surface seen, not with time: the orbit covers the scene in its
// first loop, so RSS should be flat after it. Prints a line per minute
// (frames, frames/s, RSS, peak RSS) and writes --csv (every 300 frames,
// and for hifi at the start of each later stage).
//   long_scan SCAN [--minutes 10] [--pipeline fast|hifi] [--out DIR] [--csv F]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "objscan/hifi/reconstruct.h"
#include "objscan/io/frame_source.h"
#include "objscan/pipeline/reconstruct.h"

namespace {

using Clock = std::chrono::steady_clock;

struct Memory {
  double rss_mib = 0.0, peak_mib = 0.0;
};

// VmRSS and VmHWM of /proc/self/status.
Memory memory_now() {
  Memory m;
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);) {
    double kb = 0.0;
    if (std::sscanf(line.c_str(), "VmRSS: %lf kB", &kb) == 1) m.rss_mib = kb / 1024.0;
    if (std::sscanf(line.c_str(), "VmHWM: %lf kB", &kb) == 1) m.peak_mib = kb / 1024.0;
  }
  return m;
}

// Samples memory every `every` frames into the CSV and every minute of the scan onto stdout.
class Sampler {
 public:
  Sampler(const std::string& csv, std::size_t frames_per_minute)
      : csv_(csv), per_minute_(frames_per_minute), t0_(Clock::now()) {
    if (!csv.empty()) csv_ << "frames,seconds,rss_mib,peak_mib,stage\n";
  }
  // Frames read so far: a sample at every multiple of kEvery (CSV) and of a
  // minute (stdout) passed since the last call (the hifi pipeline reports
  // once per fragment).
  void at(std::size_t frames) {
    const bool csv_due = frames / kEvery > last_ / kEvery, minute_due = frames / per_minute_ > last_ / per_minute_;
    last_ = std::max(last_, frames);
    if (!csv_due && !minute_due) return;
    const Memory m = memory_now();
    if (csv_due) row(frames, m, "frames");
    if (minute_due)
      fmt::print("minute {:2}: {:6} frames, {:6.1f} frames/s, RSS {:7.1f} MiB, peak {:7.1f} MiB\n",
                 frames / per_minute_, frames, static_cast<double>(frames) / seconds(), m.rss_mib, m.peak_mib);
    std::fflush(stdout);
  }
  // A stage of the hifi pipeline begins (after its frames are read).
  void stage(std::string_view name) {
    const Memory m = memory_now();
    row(last_, m, name);
    fmt::print("{:>12} from {:6.0f} s: RSS {:7.1f} MiB, peak {:7.1f} MiB\n", name, seconds(), m.rss_mib, m.peak_mib);
    std::fflush(stdout);
  }
  double seconds() const { return std::chrono::duration<double>(Clock::now() - t0_).count(); }

 private:
  void row(std::size_t frames, const Memory& m, std::string_view what) {
    if (csv_.is_open())
      csv_ << fmt::format("{},{:.2f},{:.1f},{:.1f},{}\n", frames, seconds(), m.rss_mib, m.peak_mib, what) << std::flush;
  }
  static constexpr std::size_t kEvery = 300;
  std::ofstream csv_;
  std::size_t per_minute_, last_ = 0;
  Clock::time_point t0_;
};

// `inner` played again and again up to `frames` frames, indices and
// timestamps continuing (its frame interval across the joins); the ground
// truth, where the scan has one, repeats with it.
class LoopedSource : public objscan::io::FrameSource {
 public:
  LoopedSource(std::unique_ptr<objscan::io::FrameSource> inner, std::size_t frames)
      : inner_(std::move(inner)), frames_(frames) {}
  std::string_view format_name() const override { return inner_->format_name(); }
  const std::filesystem::path& path() const override { return inner_->path(); }
  const objscan::PinholeCamera& camera() const override { return inner_->camera(); }
  const std::string& camera_origin() const override { return inner_->camera_origin(); }
  double depth_scale_per_m() const override { return inner_->depth_scale_per_m(); }
  std::optional<std::size_t> frame_count() const override { return frames_; }
  bool has_timestamps() const override { return inner_->has_timestamps(); }
  bool has_ground_truth() const override { return inner_->has_ground_truth(); }
  const std::string& message() const override { return inner_->message(); }
  void reset() override {
    inner_->reset();
    next_ = 0;
    loop_ = 0;
  }
  objscan::io::FrameStatus next(objscan::RgbdFrame& frame) override {
    if (next_ >= frames_) return objscan::io::FrameStatus::kEnd;
    auto status = inner_->next(frame);
    if (status == objscan::io::FrameStatus::kEnd) {
      if (loop_ == 0) loop_frames_ = next_, loop_seconds_ = last_time_ - first_time_ + interval_;
      ++loop_;
      inner_->reset();
      status = inner_->next(frame);
    }
    if (status == objscan::io::FrameStatus::kEnd) return status;  // an empty scan
    if (loop_ == 0) {
      if (next_ > 0)
        interval_ = frame.timestamp_s - last_time_;
      else
        first_time_ = frame.timestamp_s;
      last_time_ = frame.timestamp_s;
    }
    frame.index += static_cast<std::int64_t>(loop_ * loop_frames_);
    frame.timestamp_s += static_cast<double>(loop_) * loop_seconds_;
    ++next_;
    return status;
  }

 private:
  std::unique_ptr<objscan::io::FrameSource> inner_;
  std::size_t frames_, next_ = 0, loop_ = 0, loop_frames_ = 0;
  double first_time_ = 0.0, last_time_ = 0.0, interval_ = 0.0, loop_seconds_ = 0.0;
};

}  // namespace

int main(int argc, char** argv) {
  using namespace objscan;
  CLI::App app{"a long synthetic scan reconstructed while its memory is sampled"};
  double minutes = 10.0;
  std::string scan, pipeline = "fast", out = "long-scan-out", csv;
  app.add_option("scan", scan, "the scan to loop (e.g. objscan synth --frames 600 -o orbit.zip)")->required();
  app.add_option("--minutes", minutes, "scan length at 30 frames/s")->capture_default_str();
  app.add_option("--pipeline", pipeline, "fast or hifi")->capture_default_str();
  app.add_option("--out", out, "output folder")->capture_default_str();
  app.add_option("--csv", csv, "memory samples every 300 frames");
  CLI11_PARSE(app, argc, argv);

  constexpr double kFps = 30.0;
  const auto frames = static_cast<std::size_t>(minutes * 60.0 * kFps);
  Sampler sampler(csv, static_cast<std::size_t>(60.0 * kFps));
  try {
    LoopedSource source(io::open_frame_source(scan), frames);
    fmt::print("{} frames ({:.1f} min at 30 Hz) of {} looped, {}x{}, {} pipeline; at start RSS {:.1f} MiB\n", frames,
               minutes, scan, source.camera().width, source.camera().height, pipeline, memory_now().rss_mib);
    if (pipeline == "fast") {
      pipeline::ReconstructOptions o;
      const auto r = pipeline::reconstruct(source, o, out,
                                           [&](const tracking::FrameReport&, std::size_t read) { sampler.at(read); });
      fmt::print("fast: {} of {} frames tracked, {:.1f} frames/s over the frame loop, {} TSDF blocks, status {}\n",
                 r.frames_tracked, r.frames_read, r.frames_per_second, r.blocks, r.success ? "success" : "lost");
    } else {
      hifi::HifiOptions o;
      std::string current = "fragments";
      const auto r = hifi::reconstruct(source, o, out, [&](std::string_view stage, std::size_t done, auto) {
        if (stage != current) sampler.stage(current = stage);
        if (stage == "fragments") sampler.at(done);
      });
      sampler.stage("end");
      fmt::print("hifi: {} of {} frames tracked, {} fragments, {:.1f} frames/s end to end\n", r.frames_tracked,
                 r.frames_read, r.fragments.size(), static_cast<double>(r.frames_read) / sampler.seconds());
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "long_scan: {}\n", e.what());
    return 1;
  }
  const Memory m = memory_now();
  fmt::print("end: RSS {:.1f} MiB, peak {:.1f} MiB, {:.0f} s\n", m.rss_mib, m.peak_mib, sampler.seconds());
  return 0;
}
