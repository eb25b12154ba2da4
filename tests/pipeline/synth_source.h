// A FrameSource over a synthetic sequence rendered in process (no files):
// the pipeline tests feed reconstruct() with it.
#pragma once

#include <filesystem>
#include <string>

#include "objscan/io/frame_source.h"
#include "objscan/synth/handheld.h"
#include "objscan/synth/path.h"
#include "objscan/synth/scenes.h"
#include "objscan/synth/sequence.h"

namespace objscan::pipeline::testing {

class SynthSource : public io::FrameSource {
 public:
  SynthSource(const std::string& scene, const std::string& path, const synth::PathOptions& po,
              const synth::NoiseOptions& noise = synth::NoiseOptions::carmine())
      : renderer_(synth::make_scene(scene), synth::make_path(path, po), PinholeCamera::primesense().scaled(0.5), noise),
        path_("synth:" + scene + "/" + path) {}

  std::string_view format_name() const override { return "synth"; }
  const std::filesystem::path& path() const override { return path_; }
  const PinholeCamera& camera() const override { return renderer_.camera(); }
  const std::string& camera_origin() const override { return origin_; }
  double depth_scale_per_m() const override { return 1000.0; }
  std::optional<std::size_t> frame_count() const override { return renderer_.size(); }
  bool has_timestamps() const override { return true; }
  bool has_ground_truth() const override { return true; }
  io::FrameStatus next(RgbdFrame& frame) override {
    if (next_ >= renderer_.size()) return io::FrameStatus::kEnd;
    renderer_.render(next_++, frame, scratch_);
    return io::FrameStatus::kOk;
  }
  const std::string& message() const override { return message_; }
  void reset() override { next_ = 0; }

  const Trajectory& ground_truth() const { return renderer_.path(); }

 private:
  synth::SequenceRenderer renderer_;
  std::filesystem::path path_;
  std::string origin_ = "synth";
  std::string message_;
  std::size_t next_ = 0;
  synth::RenderBuffers scratch_;
};

// A handheld scan rendered in process (synth/handheld.h): frames in order,
// seek jumps; labels() are the last frame's true PixelLabels.
class HandheldSource : public io::FrameSource {
 public:
  HandheldSource(const std::string& object, const synth::HandheldOptions& o, double scale = 0.5,
                 const synth::NoiseOptions& noise = synth::NoiseOptions::carmine())
      : sequence_(object, PinholeCamera::primesense().scaled(scale), o, noise), path_("synth:handheld/" + object) {}

  std::string_view format_name() const override { return "synth"; }
  const std::filesystem::path& path() const override { return path_; }
  const PinholeCamera& camera() const override { return sequence_.camera(); }
  const std::string& camera_origin() const override { return origin_; }
  double depth_scale_per_m() const override { return 1000.0; }
  std::optional<std::size_t> frame_count() const override { return sequence_.size(); }
  bool has_timestamps() const override { return true; }
  bool has_ground_truth() const override { return true; }
  io::FrameStatus next(RgbdFrame& frame) override {
    if (next_ >= sequence_.size()) return io::FrameStatus::kEnd;
    sequence_.render(next_++, frame, scratch_, &labels_);
    return io::FrameStatus::kOk;
  }
  const std::string& message() const override { return message_; }
  void reset() override { next_ = 0; }
  void seek(std::size_t position) override { next_ = position; }

  const synth::HandheldSequence& sequence() const { return sequence_; }
  const ImageU8& labels() const { return labels_; }

 private:
  synth::HandheldSequence sequence_;
  std::filesystem::path path_;
  std::string origin_ = "synth";
  std::string message_;
  std::size_t next_ = 0;
  synth::RenderBuffers scratch_;
  ImageU8 labels_;
};

// A source whose frames [blank_begin, blank_end) have no depth (a covered
// lens): tracking is lost there while the camera moves on, so the frames
// after the gap continue the path from a pose no odometry links.
class BlankedSource : public io::FrameSource {
 public:
  BlankedSource(io::FrameSource& inner, std::size_t blank_begin, std::size_t blank_end)
      : inner_(inner), begin_(blank_begin), end_(blank_end) {}
  std::string_view format_name() const override { return inner_.format_name(); }
  const std::filesystem::path& path() const override { return inner_.path(); }
  const PinholeCamera& camera() const override { return inner_.camera(); }
  const std::string& camera_origin() const override { return inner_.camera_origin(); }
  double depth_scale_per_m() const override { return inner_.depth_scale_per_m(); }
  std::optional<std::size_t> frame_count() const override { return inner_.frame_count(); }
  bool has_timestamps() const override { return inner_.has_timestamps(); }
  bool has_ground_truth() const override { return inner_.has_ground_truth(); }
  io::FrameStatus next(RgbdFrame& frame) override {
    const io::FrameStatus st = inner_.next(frame);
    if (st == io::FrameStatus::kOk && next_ >= begin_ && next_ < end_) frame.depth_m.fill(0.0f);
    ++next_;
    return st;
  }
  const std::string& message() const override { return inner_.message(); }
  void reset() override {
    inner_.reset();
    next_ = 0;
  }

 private:
  io::FrameSource& inner_;
  std::size_t begin_, end_, next_ = 0;
};

}  // namespace objscan::pipeline::testing
