// TsdfVolume: a truncated signed distance field with colour on a sparse
// voxel-block hash (Niessner et al. 2013), fused from RGB-D frames at known
// poses (Curless & Levoy 1996; KinectFusion, Newcombe et al. 2011).
//
// Memory follows the observed surface: only blocks that a frame's truncation
// band touches are allocated, whatever the extent of the scene. The three
// operations a tracker needs every frame:
//
//   TsdfVolume volume(options);
//   volume.integrate(frame, camera, world_from_camera);     // fuse
//   volume.raycast(camera, world_from_camera, maps);        // the model's view
//   TriangleMesh mesh = volume.extract_mesh();              // marching cubes
//
// All three run in parallel (TBB) and are deterministic for a given input and
// thread count; integrate() allocates nothing in the steady state (once the
// scene's blocks exist), raycast() reuses the buffers of `maps`.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "objscan/core/camera.h"
#include "objscan/core/error.h"
#include "objscan/core/frame.h"
#include "objscan/core/geometry.h"
#include "objscan/core/se3.h"
#include "objscan/tsdf/block_hash.h"
#include "objscan/tsdf/block_pool.h"
#include "objscan/tsdf/options.h"
#include "objscan/tsdf/pixel_prep.h"
#include "objscan/tsdf/raycast.h"

namespace objscan::tsdf {

// integrate() would exceed TsdfOptions::max_blocks.
class CapacityError : public Error {
 public:
  using Error::Error;
};

// What one integrate() call did, for progress reports.
struct IntegrateStats {
  std::size_t blocks_touched = 0;    // blocks in the frame's truncation band (all updated)
  std::size_t blocks_allocated = 0;  // of those, allocated by this frame
  double allocate_ms = 0.0;          // finding and allocating the band's blocks
  double prepare_ms = 0.0;           // per-pixel planes and contour flags, packed colour
  double integrate_ms = 0.0;         // updating the blocks' voxels
};

// One voxel, as read back (tests, tools).
struct Voxel {
  float sdf_m = 0.0f;   // truncated signed distance in metres, in [-sdf_trunc, sdf_trunc] (sdf_trunc if unobserved)
  float weight = 0.0f;  // accumulated weight; 0 = never observed
  Rgb8 color;           // running mean colour
};

class TsdfVolume {
 public:
  // Throws InvalidArgument if options.check() fails.
  explicit TsdfVolume(const TsdfOptions& options = {});

  const TsdfOptions& options() const { return options_; }

  // Fuses a frame whose depth (and colour, if not empty) are `camera`'s
  // images. Throws InvalidArgument if the image sizes differ from the
  // camera's, CapacityError if max_blocks would be exceeded (the volume is
  // then unchanged).
  IntegrateStats integrate(const RgbdFrame& frame, const PinholeCamera& camera,
                           const Pose& world_from_camera);

  // Renders the zero level set from a pose, at the camera's resolution (any
  // size); see raycast.h. Reuses maps' buffers.
  void raycast(const PinholeCamera& camera, const Pose& world_from_camera, RaycastMaps& maps,
               const RaycastOptions& options = {}) const;
  // The same view, for a pose at which `depth_m` (taken by depth_camera, the
  // same optical centre and axis as `camera`, any resolution) was just
  // integrated, as a tracker's model: each ray searches only the depths that
  // depth image saw in its pixel's footprint, widened by sdf_trunc, and the
  // whole [depth_min, depth_max] (blocks found through the hash) where that
  // band holds no crossing; where the footprint saw nothing, near its
  // neighbours' depths only (raycast.h). It differs from raycast() where a
  // surface lies in front of the band (space the frame saw through: this
  // finds what is behind) and where the frame saw nothing around a pixel.
  // Throws InvalidArgument if depth_m is not depth_camera's size.
  void raycast_near(const PinholeCamera& camera, const Pose& world_from_camera, const ImageF& depth_m,
                    const PinholeCamera& depth_camera, RaycastMaps& maps, const RaycastOptions& options = {}) const;

  // Marching cubes (Lorensen & Cline 1987) over all blocks: one vertex per
  // crossing edge (shared across block borders), coloured, with normals.
  TriangleMesh extract_mesh(const MeshOptions& options = {}) const;
  // The zero-crossing points of all observed voxel edges, coloured, with normals.
  PointCloud extract_point_cloud(const MeshOptions& options = {}) const;

  // The voxel at global voxel coordinates, or nullopt if its block is not allocated.
  std::optional<Voxel> voxel(const Eigen::Vector3i& global_voxel) const;
  // The trilinear TSDF in metres at a world point, or nullopt where one of
  // the 8 voxels around it is unobserved.
  std::optional<float> sdf_at(const Eigen::Vector3f& p_in_world) const;

  std::size_t num_blocks() const { return pool_.size(); }
  // Bytes held: voxel blocks, hash table and per-frame work buffers.
  std::size_t memory_bytes() const;
  // Forgets every block (memory is kept for reuse).
  void reset();

  // The storage, for the kernels (raycast, marching cubes) and tests.
  const BlockHash& hash() const { return hash_; }
  const BlockPool& pool() const { return pool_; }

 private:
  // Finds the blocks of the frame's band, allocates new ones; fills visible_.
  std::size_t allocate_band(const ImageF& depth_m, const PinholeCamera& camera,
                            const Pose& world_from_camera);

  TsdfOptions options_;
  BlockHash hash_;
  BlockPool pool_;
  // Per-frame work buffers, kept between frames (no allocation in the steady state).
  std::vector<std::vector<std::uint64_t>> chunk_keys_;  // band candidates, per image chunk
  std::vector<std::vector<std::uint64_t>> chunk_new_;   // absent keys, per image chunk
  std::vector<std::vector<std::int32_t>> chunk_found_;  // present blocks claimed, per chunk
  std::vector<std::uint64_t> new_keys_;                 // sorted, unique new keys
  std::vector<std::int32_t> visible_;                   // blocks to update this frame
  std::vector<std::uint32_t> stamps_;                   // per block: last frame that listed it
  detail::PixelPrep pixel_prep_;                        // point-to-plane factors, contour flags, colour
  std::uint32_t frame_counter_ = 0;
};

}  // namespace objscan::tsdf
