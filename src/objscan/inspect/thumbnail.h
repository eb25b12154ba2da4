// The thumbnail of a reconstruction (what a catalog page shows, what the
// paper's Fig. 1 is made of): the mesh rasterised (rasterize.h), shaded and
// coloured, from the trajectory pose that saw most of the surface, pulled
// back along its line of sight until what it saw fits the image.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>

#include "objscan/core/camera.h"
#include "objscan/core/geometry.h"
#include "objscan/core/image.h"
#include "objscan/core/trajectory.h"
#include "objscan/inspect/coverage.h"
#include "objscan/inspect/rasterize.h"

namespace objscan::inspect {

struct ThumbnailOptions {
  int size_px = 256;                // width and height of the image
  int supersample = 2;              // rendered at size x this, then averaged down (anti-aliasing)
  double fov_deg = 40.0;            // field of view of the thumbnail camera
  double margin = 1.15;             // the framed sphere's radius times this fits the view
  double radius_percentile = 90.0;  // the framed sphere holds this share of what the view saw (outliers left out)
  RasterOptions raster;             // background and lights

  // Throws InvalidArgument naming the field.
  void check() const;
};

// Where the thumbnail is taken from.
struct ThumbnailView {
  Pose world_from_camera = Pose::Identity();
  PinholeCamera camera;                              // size_px x size_px (times supersample when rendering)
  Eigen::Vector3f target = Eigen::Vector3f::Zero();  // the point looked at
  double radius_m = 0.0;                             // of the framed sphere
  std::int64_t from_pose = -1;  // the trajectory entry it was pulled back from (-1: none, a default view)
};

// The view: from trajectory[best_pose] (coverage's best view; -1 for a
// default view from the first camera's side), looking at the median of the
// samples that pose sees, pulled back so that radius_percentile of them fit.
ThumbnailView choose_view(const TriangleMesh& mesh, std::span<const std::uint32_t> samples,
                          const Trajectory& trajectory, std::int64_t best_pose, const PinholeCamera& scan_camera,
                          const CoverageOptions& visibility, const ThumbnailOptions& options);

// The mesh seen from `view`: size_px x size_px.
ImageRgb8 render_thumbnail(const TriangleMesh& mesh, const ThumbnailView& view, const ThumbnailOptions& options);

}  // namespace objscan::inspect
