// objscan record: what record.cpp (the command line, headless recording,
// recovery, the report) and the window (record_window*.cpp, built where
// GLFW, OpenGL and Dear ImGui are found) share.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "objscan/capture/recordings.h"
#include "objscan/capture/session.h"

namespace objscan::cli {

struct RecordArgs {
  std::string device = "openni2";     // --device
  std::string output = "recordings";  // -o: the recordings folder
  std::string name;                   // --name
  std::string layout = "zip";         // --layout
  std::int64_t frames = 0;            // --frames
  double seconds = 0.0;               // --seconds
  bool no_window = false;
  bool list_devices = false;
  std::string recover;  // --recover DIR
  double rate = 1.0;    // --rate
  bool loop = false;    // --loop
  double far_m = 2.0;   // --far
  bool no_tracking = false;
  bool track = false;  // --track (headless)
  int tracker_threads = 1;
  std::string screenshot;          // --screenshot FILE
  std::int64_t after_frames = 30;  // --after-frames N
  std::string script;              // --script FILE
  std::string report;              // --report FILE
  std::string dataset;             // --dataset DIR
  int encoders = capture::RecorderOptions{}.encoders;
  int png_level = capture::RecorderOptions{}.png_level;
  int jpeg_quality = capture::RecorderOptions{}.jpeg_quality;
  std::size_t queue = capture::RecorderOptions{}.queue_frames;
  double min_free_mb = 256.0;
  double ui_fps = 60.0;  // --ui-fps: the window renders at most this often
  // Test hooks (hidden options): a slow or failing disk.
  double inject_write_delay_ms = 0.0;
  std::int64_t inject_fail_after_files = 0;
};

// What a run measured, for --report (bench/record_live.sh).
class RunReport {
 public:
  explicit RunReport(std::string file) : file_(std::move(file)) {}
  bool enabled() const { return !file_.empty(); }
  // Every 30 s: resident memory (printed to stderr), with the status then.
  void tick(double elapsed_s, const capture::SessionStatus& s, double ui_fps);
  void add_finished(const capture::RecorderStats& r);
  // Writes the JSON report (atomically): frames recorded and dropped, UI
  // frames per second, memory samples, CPU seconds and share per thread.
  void write(double elapsed_s, const capture::SessionStatus& s, std::int64_t ui_frames) const;

 private:
  std::string file_;
  double next_sample_s_ = 30.0;
  struct Sample {
    double t_s, rss_mb, ui_fps;
    std::int64_t frames_written, dropped;
  };
  std::vector<Sample> samples_;
  std::int64_t frames_ = 0, dropped_device_ = 0, dropped_queue_ = 0;
  std::vector<std::string> recordings_;
};

// The session's options from the command line (headless: no view).
capture::SessionOptions session_options(const RecordArgs& a, bool window);

// Runs the window until it is closed (or the script quits). Returns the
// exit code. In a build without GLFW/ImGui it throws IoError saying so.
int run_record_window(const RecordArgs& a, capture::Session& session, RunReport& report);

// This binary's path (for the jobs it starts: objscan reconstruct, dataset add).
std::filesystem::path self_binary();

}  // namespace objscan::cli
