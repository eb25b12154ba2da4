// objscan synth: a synthetic RGB-D scan with exact ground truth (the synth
// module) written as a Redwood scan (io::RedwoodWriter):
//   scan.zip             rgb/*.jpg and depth/*.png, the dataset's own format;
//   scan.gt.log          ground truth (the writer's sidecar, read back by the
//                        Redwood reader);
//   scan.intrinsic.json  the camera, when not the PrimeSense default;
//   scan.gt.txt          the same ground truth in TUM format, with timestamps;
//   scan.synth.json      the options, to reproduce the scan;
//   --save-masks DIR     (handheld) the exact view's object and hand pixels
//                        per frame, as reconstruct --save-masks writes them.
// --path handheld: a still camera and an object (--scene mug, bottle or toy)
// turned in the hands (synth/handheld.h); the ground truth is the camera in
// the object's frame, the reference surface synth:<object>.
// Every file is written atomically, the zip last (a zip means a complete
// scan). The same arguments give the same bytes, whatever the thread count.
#include <filesystem>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "objscan/core/atomic_file.h"
#include "objscan/core/error.h"
#include "objscan/core/progress.h"
#include "objscan/io/image_codec.h"
#include "objscan/io/redwood_format.h"
#include "objscan/io/redwood_writer.h"
#include "objscan/io/trajectory_io.h"
#include "objscan/segment/masks.h"
#include "objscan/synth/handheld.h"
#include "objscan/synth/path.h"
#include "objscan/synth/scenes.h"
#include "objscan/synth/sequence.h"
#include "subcommands.h"

namespace objscan::cli {

namespace {

namespace fs = std::filesystem;

struct SynthArgs {
  std::string scene = "tabletop";
  std::string path = "orbit";
  std::string noise = "carmine";
  std::string output;
  std::string save_masks;
  std::size_t frames = 300;
  std::uint64_t seed = 1;
  double speed = 1.0;
  int width = 640;
  int height = 480;
};

// The PrimeSense camera at another image size, with the same field of view.
PinholeCamera camera_for(int width, int height) {
  require(width >= 16 && height >= 16 && width <= 8192 && height <= 8192,
          "--width and --height must be in [16, 8192] (got {} x {})", width, height);
  const PinholeCamera c = PinholeCamera::primesense(width, height);
  c.check();
  return c;
}

synth::NoiseOptions noise_for(const std::string& name) {
  if (name == "carmine") return synth::NoiseOptions::carmine();
  if (name == "none") return synth::NoiseOptions::none();
  throw InvalidArgument(fmt::format("--noise must be carmine or none (got \"{}\")", name));
}

nlohmann::json to_json(const synth::PathOptions& p) {
  return {{"frames", p.frames}, {"fps", p.fps}, {"speed", p.speed}, {"seed", p.seed},
          {"distance_m", p.distance_m}, {"distance_variation_m", p.distance_variation_m},
          {"height_m", p.height_m}, {"height_variation_m", p.height_variation_m},
          {"sweep_m", p.sweep_m}, {"sway_rad", p.sway_rad},
          {"jitter_translation_m", p.jitter_translation_m}, {"jitter_rotation_rad", p.jitter_rotation_rad},
          {"jitter_min_hz", p.jitter_min_hz}, {"jitter_max_hz", p.jitter_max_hz},
          {"fast_growth", p.fast_growth}};
}

nlohmann::json to_json(const synth::NoiseOptions& n) {
  return {{"enabled", n.enabled}, {"baseline_m", n.baseline_m},
          {"disparity_focal_px", n.disparity_focal_px}, {"subpixel_steps", n.subpixel_steps},
          {"axial_scale", n.axial_scale}, {"lateral_scale", n.lateral_scale},
          {"min_depth_m", n.min_depth_m}, {"max_depth_m", n.max_depth_m},
          {"grazing_start_deg", n.grazing_start_deg}, {"grazing_end_deg", n.grazing_end_deg},
          {"projector_shadows", n.projector_shadows}, {"projector_offset_x_m", n.projector_offset_x_m},
          {"edge_jump_ratio", n.edge_jump_ratio}, {"edge_radius_px", n.edge_radius_px},
          {"color_sigma", n.color_sigma}};
}

nlohmann::json report(const SynthArgs& a, const synth::PathOptions& p, const synth::NoiseOptions& n,
                      const PinholeCamera& c) {
  return {{"scene", a.scene}, {"path", a.path}, {"noise", a.noise}, {"seed", a.seed},
          {"camera", {{"width", c.width}, {"height", c.height}, {"fx", c.fx}, {"fy", c.fy},
                      {"cx", c.cx}, {"cy", c.cy}}},
          {"path_options", to_json(p)}, {"noise_options", to_json(n)}};
}

// The true mask (segment/masks.h) of a frame's labels.
void mask_from_labels(const ImageU8& labels, ImageU8& mask) {
  mask.resize(labels.width(), labels.height());
  for (int y = 0; y < labels.height(); ++y)
    for (int x = 0; x < labels.width(); ++x) {
      const auto l = static_cast<synth::PixelLabel>(labels(x, y));
      mask(x, y) = l == synth::PixelLabel::kObject ? segment::kMaskObject
                   : l == synth::PixelLabel::kHand ? segment::kMaskHand
                                                   : segment::kMaskOther;
    }
}

// The object of a handheld scan: --scene, the mug for the default scene.
std::string handheld_object_for(const std::string& scene) {
  if (scene == SynthArgs{}.scene) return "mug";
  for (const std::string& n : synth::handheld_object_names())
    if (scene == n) return n;
  throw InvalidArgument(fmt::format("--path handheld turns an object: --scene must be one of {} (got \"{}\")",
                                    fmt::join(synth::handheld_object_names(), ", "), scene));
}

// Renders every frame into the writer; the ground truth.
Trajectory render_handheld(const SynthArgs& a, const PinholeCamera& camera, const synth::NoiseOptions& noise,
                           io::RedwoodWriter& writer, Progress& progress) {
  synth::HandheldOptions o;
  o.frames = a.frames;
  o.seed = a.seed;
  o.turns = a.speed;
  const synth::HandheldSequence sequence(handheld_object_for(a.scene), camera, o, noise);
  if (!a.save_masks.empty()) fs::create_directories(a.save_masks);
  RgbdFrame frame;
  synth::RenderBuffers scratch;
  ImageU8 labels, mask;
  for (std::size_t i = 0; i < sequence.size(); ++i) {
    sequence.render(i, frame, scratch, a.save_masks.empty() ? nullptr : &labels);
    writer.add(frame);
    if (!a.save_masks.empty()) {
      mask_from_labels(labels, mask);
      // Named by the zip's frame numbers, as the reader (and reconstruct --save-masks) numbers them.
      io::write_png_u8(segment::mask_file(a.save_masks, io::RedwoodWriterOptions{}.first_frame_number + frame.index),
                       mask);
    }
    progress.update(i + 1, "rendering");
  }
  return sequence.object_from_camera();
}

Trajectory render_path(const SynthArgs& a, const PinholeCamera& camera, const synth::NoiseOptions& noise,
                       const synth::PathOptions& path_options, io::RedwoodWriter& writer, Progress& progress) {
  require(a.save_masks.empty(), "--save-masks is for --path handheld (the masks of object and hands)");
  const Trajectory path = synth::make_path(a.path, path_options);
  const synth::SequenceRenderer sequence(synth::make_scene(a.scene), path, camera, noise, {}, a.seed);
  RgbdFrame frame;
  synth::RenderBuffers scratch;
  for (std::size_t i = 0; i < sequence.size(); ++i) {
    sequence.render(i, frame, scratch);
    writer.add(frame);
    progress.update(i + 1, "rendering");
  }
  return path;
}

void run(const SynthArgs& a) {
  const fs::path zip = a.output;
  require(zip.extension() == ".zip", "-o {}: the scan must be a .zip file", a.output);
  const PinholeCamera camera = camera_for(a.width, a.height);
  const synth::NoiseOptions noise = noise_for(a.noise);
  synth::PathOptions path_options;
  path_options.frames = a.frames;
  path_options.speed = a.speed;
  path_options.seed = a.seed;
  const bool handheld = a.path == "handheld";
  const std::string scene = handheld ? handheld_object_for(a.scene) : a.scene;

  io::RedwoodWriter writer(zip, camera);
  Progress progress("frames", a.frames);
  const Trajectory path = handheld ? render_handheld(a, camera, noise, writer, progress)
                                   : render_path(a, camera, noise, path_options, writer, progress);
  progress.update(a.frames, "zipping");
  const fs::path gt_tum = io::redwood_sidecar(zip, ".gt.txt");
  // The zip's frame numbers (the writer counts from first_frame_number), as in .gt.log.
  Trajectory gt = path;
  for (std::size_t i = 0; i < gt.size(); ++i)
    gt[i].index = io::RedwoodWriterOptions{}.first_frame_number + static_cast<std::int64_t>(i);
  io::write_tum_trajectory(gt_tum, gt);
  nlohmann::json meta = report(a, path_options, noise, camera);
  meta["scene"] = scene;
  if (handheld) meta["ground_truth"] = "camera in the object's frame; reference surface synth:" + scene;
  write_file_atomic(io::redwood_sidecar(zip, ".synth.json"), meta.dump(2) + "\n");
  writer.close();
  progress.finish();
  fmt::print("{}: {} frames of synth:{} along '{}', noise {}, seed {}; ground truth {} and {}\n", zip.string(),
             path.size(), scene, a.path, a.noise, a.seed,
             io::redwood_sidecar(zip, io::kRedwoodGroundTruthSuffix).string(), gt_tum.string());
}

}  // namespace

void add_synth(CLI::App& sub) {
  auto a = std::make_shared<SynthArgs>();
  sub.add_option("--scene", a->scene, fmt::format("scene: {}", fmt::join(synth::scene_names(), ", ")))
      ->capture_default_str();
  sub.add_option("--path", a->path,
                 fmt::format("camera path: {}, or handheld (a still camera, the object --scene {} turned in the hands)",
                             fmt::join(synth::path_names(), ", "), fmt::join(synth::handheld_object_names(), "|")))
      ->capture_default_str();
  sub.add_option("--frames", a->frames, "number of frames (30 per second)")->capture_default_str();
  sub.add_option("--noise", a->noise, "sensor model: carmine (PrimeSense Carmine) or none (exact)")
      ->capture_default_str();
  sub.add_option("--seed", a->seed, "seed of the path's variations, jitter and sensor noise")
      ->capture_default_str();
  sub.add_option("--speed", a->speed, "loops (orbit, fast), sweeps (wall, floor) or turns (handheld) over the frames")
      ->capture_default_str();
  sub.add_option("--width", a->width, "image width, pixels (same field of view)")->capture_default_str();
  sub.add_option("--height", a->height, "image height, pixels (same field of view)")->capture_default_str();
  sub.add_option("-o,--output", a->output, "the scan to write: a Redwood .zip")->required();
  sub.add_option("--save-masks", a->save_masks,
                 "handheld: write each frame's true object (255) and hand (128) pixels as DIR/NNNNNN.png");
  sub.callback([a] { run(*a); });
}

}  // namespace objscan::cli
