// Handheld scans (issue 21): a still camera watches an object turned in the
// hands. The static background is learned first (segment/background.h);
// then every frame is segmented on the reader's thread (segment/
// segmenter.h) and only the object's pixels keep their depth, so the fast
// pipeline's tracker (hybrid odometry, validation, recovery, honest status)
// estimates the camera in the object's frame against the object's own
// model, a small TSDF of fine voxels, and the mesh is the object alone.
// Outputs as reconstruct() (mesh.ply, trajectory.txt: the camera in the
// object's frame, report.json with "segmentation" and the mode's evidence),
// and with save_masks the mask of every frame (segment/masks.h).
#pragma once

#include <filesystem>

#include "objscan/pipeline/reconstruct.h"
#include "objscan/segment/background.h"
#include "objscan/segment/segmenter.h"

namespace objscan::pipeline {

struct HandheldOptions {
  segment::BackgroundOptions background;  // how the still camera's background is learned
  segment::SegmentOptions segment;        // how the object is found in each frame
  // The object's model: voxel edge (truncation 5 voxels). Synthetic scans
  // (600 frames, Carmine noise), camera-in-object ATE at 2 / 1.5 / 1 / 0.75
  // mm voxels: mug 3.9 / 2.8 / 2.3 / 3.4 mm, bottle 13.0 / 11.4 / 6.0 / 5.5,
  // toy 12.1 / 8.1 / 5.2 / 4.3; 60-75 frames/s for each.
  double voxel_size_m = 0.001;
  // Weight of the photometric term (eq. (1) of Choi 2016; stationary: 1).
  // The light stays with the room while the object turns, so its shading
  // moves across it and the frame-to-frame photometric term follows it a
  // little each frame; but where the shape has a symmetry (a bottle's
  // axis, a mug with its handle hidden) only the texture holds the rotation.
  // Synthetic scans, Carmine noise, 600 frames, camera-in-object ATE at
  // lambda 1 / 0.3 / 0.1 / 0.03: mug 4.8 / 3.6 / 3.9 / 4.6 mm, bottle 11.8 /
  // 13.7 / 17.2 / 26.2 mm.
  double lambda_rgbd = 0.3;
  std::filesystem::path save_masks;  // write each frame's mask here (empty: none)

  void check() const;
};

// The tracker's settings for an object that fills a small part of the
// image: the given voxel, a 5-voxel truncation, a finer model raycast,
// full-resolution odometry with the given photometric weight, a degeneracy
// test for a small object, and no minimum share of valid depth beyond a
// few hundred pixels.
void configure_for_object(tracking::TrackerOptions& tracker, double voxel_size_m, double lambda_rgbd);

// Reconstructs the object of a handheld scan into outdir (see the file
// comment). options.tracker is changed by configure_for_object. Throws as
// reconstruct() does.
ReconstructResult reconstruct_handheld(io::FrameSource& source, const ReconstructOptions& options,
                                       const HandheldOptions& handheld, const std::filesystem::path& outdir,
                                       const FrameCallback& on_frame = {});

}  // namespace objscan::pipeline
