// objscan record: the scanning app of the paper (Choi et al. 2016, sec. 2):
// a live colour feed with everything beyond 2 m in red, Space to start and
// stop recording, a recordings mode; crash-safe recording (capture/recorder.h)
// and live tracking feedback. The window is record_window*.cpp; this file is
// the command line, headless recording (--no-window), --list-devices,
// --recover and the --report of a run. Every start first finishes the
// recordings a crash left behind in the output folder (capture/recovery.h).
//
// Exit codes: 0 done; 1 error; 2 bad command line; 4 the recording stopped
// before what was asked (disk full, a write failed, the device ended early).
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <memory>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "objscan/capture/device.h"
#include "objscan/capture/recovery.h"
#include "objscan/capture/thread_stats.h"
#include "objscan/core/atomic_file.h"
#include "objscan/core/error.h"
#include "record_app.h"
#include "subcommands.h"
#include "version.h"

namespace objscan::cli {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr int kExitStoppedEarly = 4;

std::atomic<bool> g_interrupted{false};
extern "C" void on_interrupt(int) { g_interrupted = true; }

std::string app_name() { return fmt::format("objscan {}", kVersion); }

capture::RecorderHooks injected_hooks(const RecordArgs& a) {
  capture::RecorderHooks h;
  if (a.inject_write_delay_ms <= 0 && a.inject_fail_after_files <= 0) return h;
  auto files = std::make_shared<std::atomic<std::int64_t>>(0);
  h.write_file = [a, files](const fs::path& file, std::string_view bytes) {
    if (a.inject_write_delay_ms > 0)
      std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(a.inject_write_delay_ms));
    // Frames' files only: the sidecar's rewrites come at times that vary.
    if (a.inject_fail_after_files > 0 && file.extension() != ".json" && ++*files > a.inject_fail_after_files)
      throw_for_file<IoError>(file.string(), "write failed: No space left on device (injected)");
    capture::write_whole_file(file, bytes);
  };
  return h;
}

void print_recovery(const fs::path& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return;
  capture::RecoveryOptions o;
  o.app = app_name();
  for (const capture::RecoveryResult& r : capture::recover_recordings(folder, o))
    fmt::print(stderr, "objscan record: {}\n", r.message);
}

std::string describe(const capture::RecorderStats& s) {
  return fmt::format("{}: {} frames, {:.1f} s, dropped {} (device {}, queue {}), stopped: {}{}",
                     s.result.empty() ? s.name : s.result.string(), s.frames_written, s.elapsed_s, s.dropped(),
                     s.dropped_device, s.dropped_queue, s.stop_reason,
                     s.stop_detail.empty() ? "" : " (" + s.stop_detail + ")");
}

bool stopped_early(const RecordArgs& a, const capture::RecorderStats& s) {
  if (s.failed || s.stop_reason == "disk full" || s.stop_reason == "write failed" || s.stop_reason == "device failed")
    return true;
  return s.stop_reason == "device ended" && (a.frames > 0 || a.seconds > 0);
}

int run_headless(const RecordArgs& a, capture::Session& session, RunReport& report) {
  if (!session.start_recording()) throw IoError(session.status().start_error);
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  const auto start = Clock::now();
  while (session.recording()) {
    if (g_interrupted) session.stop_recording("interrupted");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (report.enabled())
      report.tick(std::chrono::duration<double>(Clock::now() - start).count(), session.status(), 0.0);
  }
  session.wait_idle();
  int code = 0;
  for (const capture::RecorderStats& s : session.take_finished()) {
    report.add_finished(s);
    fmt::print("{}\n", describe(s));
    if (stopped_early(a, s)) code = kExitStoppedEarly;
  }
  if (report.enabled()) report.write(std::chrono::duration<double>(Clock::now() - start).count(), session.status(), 0);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (code != 0) throw ExitWith{code, "the recording stopped before it was asked to (see above)"};
  return 0;
}

void list_devices() {
  for (const capture::DeviceListEntry& d : capture::list_devices()) fmt::print("{:<16} {}\n", d.spec, d.description);
}

void run(const RecordArgs& a) {
  if (a.list_devices) return list_devices();
  if (!a.recover.empty()) {
    require(fs::is_directory(a.recover), "--recover {}: no such folder", a.recover);
    print_recovery(a.recover);
    return;
  }
  const capture::SessionOptions options = session_options(a, !a.no_window);
  options.check();
  print_recovery(a.output);
  capture::DeviceOptions d;
  d.rate = a.rate;
  d.loop = a.loop;
  auto device = capture::open_device(a.device, d);
  capture::Session session(std::move(device), options, injected_hooks(a));
  RunReport report(a.report);
  const int code = a.no_window ? run_headless(a, session, report) : run_record_window(a, session, report);
  if (code != 0) throw ExitWith{code, ""};
}

}  // namespace

capture::SessionOptions session_options(const RecordArgs& a, bool window) {
  capture::SessionOptions o;
  capture::RecorderOptions& r = o.recorder;
  r.folder = a.output;
  r.name = a.name;
  r.layout = a.layout;
  r.encoders = a.encoders;
  r.png_level = a.png_level;
  r.jpeg_quality = a.jpeg_quality;
  r.queue_frames = a.queue;
  require(a.min_free_mb >= 0, "--min-free-mb {} must not be negative", a.min_free_mb);
  r.min_free_bytes = static_cast<std::uint64_t>(a.min_free_mb * 1024.0 * 1024.0);
  r.app = app_name();
  o.view.far_m = a.far_m;
  o.tracker.threads = a.tracker_threads;
  o.live_view = window;
  o.live_tracking = window ? !a.no_tracking : a.track;
  o.max_frames = a.frames;
  o.max_seconds = a.seconds;
  return o;
}

fs::path self_binary() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path("objscan") : p;
}

void RunReport::tick(double elapsed_s, const capture::SessionStatus& s, double ui_fps) {
  if (elapsed_s < next_sample_s_) return;
  next_sample_s_ += 30.0;
  const double rss = capture::resident_memory_mb();
  const std::int64_t written = frames_ + (s.recording ? s.recording->frames_written : 0);
  const std::int64_t dropped = dropped_device_ + dropped_queue_ + (s.recording ? s.recording->dropped() : 0);
  samples_.push_back({elapsed_s, rss, ui_fps, written, dropped});
  fmt::print(stderr, "objscan record: {:.0f} s: RSS {:.1f} MB, UI {:.1f} fps, {} frames written, {} dropped\n",
             elapsed_s, rss, ui_fps, written, dropped);
}

void RunReport::add_finished(const capture::RecorderStats& r) {
  frames_ += r.frames_written;
  dropped_device_ += r.dropped_device;
  dropped_queue_ += r.dropped_queue;
  recordings_.push_back(r.result.string());
}

void RunReport::write(double elapsed_s, const capture::SessionStatus& s, std::int64_t ui_frames) const {
  if (file_.empty()) return;
  nlohmann::json threads = nlohmann::json::array();
  for (const capture::ThreadCpu& t : capture::thread_cpu_times())
    threads.push_back({{"name", t.name},
                       {"threads", t.threads},
                       {"cpu_s", t.cpu_s},
                       {"cores", elapsed_s > 0 ? t.cpu_s / elapsed_s : 0.0}});
  nlohmann::json samples = nlohmann::json::array();
  for (const Sample& x : samples_)
    samples.push_back({{"t_s", x.t_s},
                       {"rss_mb", x.rss_mb},
                       {"ui_fps", x.ui_fps},
                       {"frames_written", x.frames_written},
                       {"dropped", x.dropped}});
  const nlohmann::json j = {
      {"device", s.device.spec},
      {"elapsed_s", elapsed_s},
      {"device_frames", s.frames_seen},
      {"ui_frames", ui_frames},
      {"ui_fps", elapsed_s > 0 ? ui_frames / elapsed_s : 0.0},
      {"recorded",
       {{"frames", frames_},
        {"dropped_device", dropped_device_},
        {"dropped_queue", dropped_queue_},
        {"recordings", recordings_}}},
      {"tracker",
       {{"tracked", s.tracker.tracked},
        {"skipped", s.tracker.skipped},
        {"accepted", s.tracker.accepted},
        {"restarts", s.tracker.restarts},
        {"state", s.tracker.state}}},
      {"rss_mb", capture::resident_memory_mb()},
      {"samples", samples},
      {"threads", threads},
  };
  write_file_atomic(file_, j.dump(2) + "\n");
}

void add_record(CLI::App& sub) {
  auto a = std::make_shared<RecordArgs>();
  sub.add_option("--device", a->device,
                 "openni2[:URI] (a camera), oni:FILE, replay:SCAN (any scan objscan reads), synth:SCENE[,path=P,"
                 "frames=N,noise=carmine|none,seed=S]")
      ->capture_default_str();
  sub.add_option("-o,--output", a->output, "the recordings folder")->capture_default_str();
  sub.add_option("--name", a->name, "name of the (first) recording (default scan-YYYYmmdd-HHMMSS; never reused)");
  sub.add_option("--layout", a->layout, "a stopped recording becomes: zip (stored) or folder")
      ->check(CLI::IsMember({"zip", "folder"}))
      ->capture_default_str();
  sub.add_option("--frames", a->frames, "stop a recording after N frames (0: no limit)")->capture_default_str();
  sub.add_option("--seconds", a->seconds, "stop a recording after S seconds (0: no limit)")->capture_default_str();
  sub.add_flag("--no-window", a->no_window,
               "record at once, without a window, until --frames/--seconds, the device "
               "ends or Ctrl-C");
  sub.add_flag("--list-devices", a->list_devices, "list the cameras and the virtual devices, and exit");
  sub.add_option("--recover", a->recover, "finish the recordings a crash left in this folder, and exit");
  sub.add_option("--rate", a->rate, "replay:, oni:, synth: speed (1 = recorded rate, 0 = lock-step)")
      ->capture_default_str();
  sub.add_flag("--loop", a->loop, "replay: start again at the end (frame numbers go on)");
  sub.add_option("--far", a->far_m, "depth beyond this is shown red, metres (the paper: 2)")->capture_default_str();
  sub.add_flag("--no-tracking", a->no_tracking, "window: no live tracking feedback");
  sub.add_flag("--track", a->track, "--no-window: run the live tracker too (its state goes to --report)");
  sub.add_option("--tracker-threads", a->tracker_threads, "cores the live tracker may use")->capture_default_str();
  sub.add_option("--screenshot", a->screenshot, "save a PNG of the whole window (and FILE.json) and exit");
  sub.add_option("--after-frames", a->after_frames, "--screenshot: after this many UI frames")->capture_default_str();
  sub.add_option("--script", a->script, "timed key presses and commands (\"30 space\", \"90 screenshot a.png\")");
  sub.add_option("--report", a->report, "write a JSON report of the run (frames, drops, UI fps, memory, CPU/thread)");
  sub.add_option("--dataset", a->dataset, "recordings mode: the dataset catalog (categories, add to catalog)");
  sub.add_option("--encoders", a->encoders, "encoder threads")->capture_default_str();
  sub.add_option("--png-level", a->png_level, "depth PNG compression level, 0-9")->capture_default_str();
  sub.add_option("--jpeg-quality", a->jpeg_quality, "colour JPEG quality, 1-100")->capture_default_str();
  sub.add_option("--queue", a->queue, "frames the recorder's queue holds")->capture_default_str();
  sub.add_option("--min-free-mb", a->min_free_mb, "stop recording when less disk space than this is free")
      ->capture_default_str();
  sub.add_option("--ui-fps", a->ui_fps, "the window renders at most this many frames per second")
      ->capture_default_str();
  sub.add_option("--inject-write-delay-ms", a->inject_write_delay_ms, "tests: a slow disk")->group("");
  sub.add_option("--inject-fail-after-files", a->inject_fail_after_files, "tests: a failing disk")->group("");
  sub.callback([a] { run(*a); });
}

}  // namespace objscan::cli
