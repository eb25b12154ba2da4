// Headless recording throughput (objscan record's recorder, capture/
// recorder.h): 640x480 frames pushed as fast as the queue takes them,
// encoded (JPEG q90 colour, 16-bit PNG depth) and written whole by N encoder
// threads, then zipped (stored) on stop: frames/s end to end, bytes per
// frame, and the CPU seconds per frame of the whole process. Frames: the
// first 60 of ../shared/data/7scenes-redkitchen (real Kinect v1 noise and
// holes, decoded in the setup), else 60 synthetic tabletop frames.
// The goal: >= 60 frames/s (2x real time at 30 Hz) on this 2-core machine;
// the default (PNG level 1, 2 encoders) is chosen from these figures.
#include <cstdlib>
#include <filesystem>
#include <thread>

#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <unistd.h>

#include "objscan/capture/device.h"
#include "objscan/capture/recorder.h"

namespace objscan::capture {
namespace {

namespace fs = std::filesystem;

constexpr int kFrames = 60;

std::string frames_origin;

const std::vector<CapturedFrame>& frames() {
  static const std::vector<CapturedFrame> all = [] {
    fs::path root = std::getenv("OBJSCAN_SHARED_DATA") ? fs::path(std::getenv("OBJSCAN_SHARED_DATA"))
                                                       : fs::path(OBJSCAN_SOURCE_DIR).parent_path() / "shared" / "data";
    const fs::path kitchen = root / "7scenes-redkitchen";
    const bool real = fs::exists(kitchen);
    frames_origin = real ? "7-Scenes" : "synth:tabletop";
    DeviceOptions o;
    o.rate = 0.0;
    auto d = open_device(real ? "replay:" + kitchen.string() : std::string("synth:tabletop"), o);
    std::vector<CapturedFrame> out(kFrames);
    for (CapturedFrame& f : out) d->read(f, 1000);
    return out;
  }();
  return all;
}

double process_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// Args: PNG level, encoders, zip (1) or folder (0).
void BM_RecordHeadless(benchmark::State& state) {
  const auto& input = frames();
  const fs::path dir = fs::temp_directory_path() / ("objscan-bench-record-" + std::to_string(::getpid()));
  DeviceInfo device;
  device.camera = PinholeCamera::primesense();
  device.camera.width = input[0].depth_mm.width();
  device.camera.height = input[0].depth_mm.height();
  RecorderOptions o;
  o.folder = dir;
  o.png_level = static_cast<int>(state.range(0));
  o.encoders = static_cast<int>(state.range(1));
  o.layout = state.range(2) ? "zip" : "folder";
  o.min_free_bytes = 64 << 20;
  std::int64_t frames_done = 0;
  std::uint64_t bytes = 0;
  double cpu = 0;
  for (auto _ : state) {
    const double cpu0 = process_cpu_s();
    Recorder rec(device, o);
    for (int i = 0; i < kFrames; ++i) {
      CapturedFrame f = input[static_cast<std::size_t>(i)];
      f.number = i + 1;
      f.timestamp_us = i * 33333;
      while (!rec.queue_has_room()) std::this_thread::sleep_for(std::chrono::microseconds(200));
      rec.push(f);
    }
    rec.stop();
    const RecorderStats s = rec.wait();
    cpu += process_cpu_s() - cpu0;
    frames_done += s.frames_written;
    bytes += s.bytes_written;
    state.PauseTiming();
    fs::remove_all(dir);
    state.ResumeTiming();
  }
  state.SetItemsProcessed(frames_done);
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(frames_done), benchmark::Counter::kIsRate);
  state.counters["kB_per_frame"] = static_cast<double>(bytes) / 1024.0 / std::max<std::int64_t>(1, frames_done);
  state.counters["cpu_ms_per_frame"] = 1000.0 * cpu / std::max<std::int64_t>(1, frames_done);
  state.SetLabel(frames_origin);
}
BENCHMARK(BM_RecordHeadless)
    ->ArgNames({"png", "encoders", "zip"})
    ->Args({1, 1, 1})
    ->Args({1, 2, 1})
    ->Args({3, 2, 1})
    ->Args({6, 2, 1})
    ->Args({1, 2, 0})
    ->Args({1, 4, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);

}  // namespace
}  // namespace objscan::capture
