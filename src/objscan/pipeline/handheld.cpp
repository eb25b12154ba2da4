#include "objscan/pipeline/handheld.h"

#include <algorithm>
#include <system_error>

#include "objscan/core/error.h"
#include "objscan/io/image_codec.h"
#include "objscan/segment/masks.h"

namespace objscan::pipeline {

namespace fs = std::filesystem;

namespace {

// Keeps the depth of the object's pixels only; writes the masks.
class ObjectFilter : public FrameFilter {
 public:
  ObjectFilter(segment::Segmenter segmenter, fs::path masks)
      : segmenter_(std::move(segmenter)), masks_(std::move(masks)) {}

  void apply(RgbdFrame& frame) override {
    segmenter_.segment(frame, mask_);
    for (int y = 0; y < mask_.height(); ++y)
      for (int x = 0; x < mask_.width(); ++x)
        if (mask_(x, y) != segment::kMaskObject) frame.depth_m(x, y) = 0.0f;
    if (!masks_.empty()) io::write_png_u8(segment::mask_file(masks_, frame.index), mask_);
  }
  nlohmann::json report() const override {
    nlohmann::json j = segmenter_.summary();
    j["masks"] = masks_.empty() ? nlohmann::json(nullptr) : nlohmann::json(masks_.string());
    return j;
  }

 private:
  segment::Segmenter segmenter_;
  fs::path masks_;
  ImageU8 mask_;
};

// Shows the segmenter the scan's first frames (every third of the first
// 3 x training_frames), so that the first frame is segmented with the
// trained hand colours; then resets the source.
void train_hand_colors(io::FrameSource& source, segment::Segmenter& segmenter) {
  RgbdFrame frame;
  const int n = segmenter.options().training_frames;
  for (int k = 0; k < n; ++k) {
    source.seek(static_cast<std::size_t>(3 * k));
    const io::FrameStatus st = source.next(frame);
    if (st == io::FrameStatus::kEnd) break;
    if (st == io::FrameStatus::kOk) segmenter.train(frame);
  }
  source.reset();
}

}  // namespace

void HandheldOptions::check() const {
  background.check();
  segment.check();
  require(voxel_size_m > 0.0 && voxel_size_m <= 0.05, "handheld: the object's voxel must be in (0, 0.05] m (got {})",
          voxel_size_m);
  require(lambda_rgbd >= 0.0, "handheld: the photometric weight must be >= 0 (got {})", lambda_rgbd);
}

void configure_for_object(tracking::TrackerOptions& t, double voxel_size_m, double lambda_rgbd) {
  t.tsdf.voxel_size_m = voxel_size_m;
  t.tsdf.sdf_trunc_m = 5.0 * voxel_size_m;
  t.model_scale = std::max(t.model_scale, 0.25);
  t.min_valid_depth = 0.0003;
  // The information matrix is normalised with the mean depth: for an object
  // a tenth of that across, rotation and translation are nearly coupled by
  // its size, not by degeneracy.
  t.odometry.degenerate_eigenvalue = std::min(t.odometry.degenerate_eigenvalue, 1e-5);
  // An object is a few thousand pixels: ICP and the photometric term use
  // them all (the full-resolution level).
  t.odometry.icp_finest_level = 0;
  t.odometry.rgbd_finest_level = 0;
  t.odometry.lambda_rgbd = lambda_rgbd;
}

ReconstructResult reconstruct_handheld(io::FrameSource& source, const ReconstructOptions& options,
                                       const HandheldOptions& handheld, const fs::path& outdir,
                                       const FrameCallback& on_frame) {
  handheld.check();
  ReconstructOptions o = options;
  configure_for_object(o.tracker, handheld.voxel_size_m, handheld.lambda_rgbd);
  o.check();
  if (!handheld.save_masks.empty()) {
    std::error_code ec;
    fs::create_directories(handheld.save_masks, ec);
    if (!fs::is_directory(handheld.save_masks))
      throw_for_file<IoError>(handheld.save_masks.string(), "cannot create the masks folder");
  }
  segment::BackgroundModel background = segment::learn_background(source, handheld.background);
  segment::Segmenter segmenter(std::move(background), handheld.segment);
  train_hand_colors(source, segmenter);
  ObjectFilter filter(std::move(segmenter), handheld.save_masks);
  return reconstruct(source, o, outdir, on_frame, &filter);
}

}  // namespace objscan::pipeline
