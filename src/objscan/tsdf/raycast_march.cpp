// The per-ray march (KinectFusion sec. 3.5, with voxel hashing's empty-space
// skipping, Niessner et al. 2013 sec. 5): positions are in voxel units and
// the ray parameter t is the depth along the optical axis, in metres.
//
// The ray starts where it enters the first near-surface box of its tile's
// blocks (raycast_bins.h: the block's voxels near the surface, grown by
// kNearBoxMarginVox), so it starts a couple of voxels in front of the surface.
// Coarse mode: unallocated blocks and blocks of free space only (min_tsdf far
// above 0) are crossed in one step, other voxels are read at the nearest voxel
// and stepped over by the distance the tsdf promises. Fine mode (within
// kNearVox of the surface): trilinear samples take secant steps until the
// sign changes; the crossing is then refined by the secant method.
#include <algorithm>
#include <cmath>

#include "objscan/tsdf/raycast_kernel.h"

namespace objscan::tsdf::detail {

namespace {

constexpr float kNearVox = 1.5f;      // closer than this (voxels, by the tsdf) to the surface: fine mode
constexpr float kMinStepVox = 0.5f;   // smallest step, voxels
constexpr int kRefineIterations = 1;  // secant steps after bracketing the crossing

struct Ray {
  Eigen::Vector3f o, d, inv_d;  // p(t) = o + t d, voxel units; inv_d = 1 / d per axis
  float t_per_vox;              // metres of depth per voxel travelled
  float u, v;                   // its pixel
  Eigen::Vector3f at(float t) const { return o + t * d; }
};

// The last positive sample: none, a nearest-voxel one (far from the surface,
// or a skipped free block) or a trilinear one.
struct Prev {
  enum Kind { kNone, kFar, kNear } kind = kNone;
  float t = 0.0f, f = 0.0f;
};

// The depth at which the ray leaves the box [lo, lo + side] (voxel units).
float box_exit(const Ray& ray, const Eigen::Vector3f& lo, float side) {
  float t = 1e30f;
  for (int a = 0; a < 3; ++a) {
    const float ta = (lo[a] - ray.o[a]) * ray.inv_d[a], tb = (lo[a] + side - ray.o[a]) * ray.inv_d[a];
    t = std::min(t, std::max(ta, tb));
  }
  return t;
}

// The depth at which the ray enters the box [lo, hi] (voxel units), or 1e30
// if it misses it (slab test).
float box_entry(const Ray& ray, const float* lo, const float* hi, float t_min) {
  float t0 = t_min, t1 = 1e30f;
  for (int a = 0; a < 3; ++a) {
    const float ta = (lo[a] - ray.o[a]) * ray.inv_d[a], tb = (hi[a] - ray.o[a]) * ray.inv_d[a];
    t0 = std::max(t0, std::min(ta, tb));
    t1 = std::min(t1, std::max(ta, tb));
  }
  return t0 <= t1 ? t0 : 1e30f;
}

// The depth at which the ray leaves block b's nearest-voxel region [8b - 0.5, 8b + 7.5).
float block_exit(const Ray& ray, float t, int bx, int by, int bz) {
  const Eigen::Vector3f lo = Eigen::Vector3f(static_cast<float>(bx), static_cast<float>(by), static_cast<float>(bz)) *
                                 static_cast<float>(kBlockSide) - Eigen::Vector3f::Constant(0.5f);
  return std::max(box_exit(ray, lo, kBlockSide), t) + 1e-3f * ray.t_per_vox;
}

// The first entry of the ray into a near-surface box of the tile's blocks.
// The list is nearest first by the boxes' smallest depth,
// which bounds every entry into them: the scan stops at the first farther box.
// Boxes whose projection misses the pixel are passed over before the slab test.
float first_entry(const Ray& ray, const TileBlocks& tile, float t_min) {
  float best = 1e30f;
  for (const std::int32_t* b = tile.first; b != tile.last; ++b) {
    const BlockFootprint& f = tile.footprints[*b];
    if (f.zmin > best) break;
    if (ray.u < f.u0 || ray.u > f.u1 || ray.v < f.v0 || ray.v > f.v1) continue;  // the pixel is outside its projection
    best = std::min(best, box_entry(ray, f.lo, f.hi, t_min));
  }
  return best;
}

// Secant refinement of a bracket fa > 0 >= fb; returns the crossing depth.
float refine(VoxelReader& reader, const Ray& ray, float ta, float fa, float tb, float fb) {
  for (int i = 0; i < kRefineIterations; ++i) {
    const float t = ta + (tb - ta) * math::zero_crossing(fa, fb);
    float f;
    if (!reader.trilinear(ray.at(t), f)) break;
    if (f > 0.0f) {
      ta = t;
      fa = f;
    } else {
      tb = t;
      fb = f;
    }
  }
  return ta + (tb - ta) * math::zero_crossing(fa, fb);
}

// Normal (gradient of the trilinear interpolant) and colour at the hit.
void shade_hit(VoxelReader& reader, const Eigen::Vector3f& q, bool want_normal, bool want_color, RayHit& hit) {
  const int x0 = floor_to_int(q.x()), y0 = floor_to_int(q.y()), z0 = floor_to_int(q.z());
  float f[8];
  const VoxelBlock* blocks[8];
  int index[8];
  if (!(want_color ? reader.load_cell(x0, y0, z0, f, blocks, index) : reader.load_cell(x0, y0, z0, f))) return;
  const float fx = q.x() - static_cast<float>(x0), fy = q.y() - static_cast<float>(y0),
              fz = q.z() - static_cast<float>(z0);
  if (want_normal) {
    float g[3];
    math::trilinear_gradient(f, fx, fy, fz, g);
    const Eigen::Vector3f n(g[0], g[1], g[2]);
    const float len = n.norm();
    if (len > 0.0f) hit.normal_in_world = n / len;
  }
  if (want_color) {
    float cr[8], cg[8], cb[8];
    for (int c = 0; c < 8; ++c) {
      cr[c] = blocks[c]->r[index[c]];
      cg[c] = blocks[c]->g[index[c]];
      cb[c] = blocks[c]->b[index[c]];
    }
    hit.rgb[0] = math::trilinear(cr, fx, fy, fz);
    hit.rgb[1] = math::trilinear(cg, fx, fy, fz);
    hit.rgb[2] = math::trilinear(cb, fx, fy, fz);
  }
}

// The next depth after a positive trilinear sample f at t: the distance the
// tsdf promises, or the secant prediction from the previous near sample.
float near_step(const RayParams& p, const Ray& ray, const Prev& prev, float t, float f) {
  float step_vox = f * p.trunc_vox;
  if (prev.kind == Prev::kNear && prev.f > f) {
    const float secant_vox = (t - prev.t) / ray.t_per_vox * f / (prev.f - f);
    step_vox = std::min(std::max(step_vox, secant_vox), 0.5f * p.trunc_vox);
  }
  return t + std::max(step_vox, kMinStepVox) * ray.t_per_vox;
}

// The next depth after a nearest-voxel sample fn (> kNearVox / trunc_vox):
// to kNearVox short of the surface by the tsdf's distance, or by the secant
// through the previous far sample where the field is not clamped (exact on a
// plane; an overshoot of up to sdf_trunc lands in the negative band, which
// then brackets the crossing).
float far_step(const RayParams& p, const Ray& ray, const Prev& prev, float t, float fn) {
  float step_vox = fn * p.trunc_vox - kNearVox;
  if (prev.kind == Prev::kFar && prev.f < 1.0f && prev.f > fn) {  // a clamped sample is no distance
    const float to_zero_vox = (t - prev.t) / ray.t_per_vox * fn / (prev.f - fn);
    step_vox = std::min(std::max(step_vox, to_zero_vox - kNearVox), p.trunc_vox);
  }
  return t + std::max(step_vox, 1.0f) * ray.t_per_vox;
}

// The state of one ray's march.
struct March {
  float t;
  Prev prev;
  bool fine = false;
  const float* interval;       // the depth interval the ray is in (or the next one)
  const float* intervals_end;  // the end of the (z0, z1) pairs that may hold surface
};

// Moves past the depth intervals that end before t; if t falls in a gap
// between intervals (no block there), jumps to the next one. False when no
// interval is left.
bool skip_gaps(March& m) {
  while (m.interval != m.intervals_end && m.interval[1] < m.t) m.interval += 2;
  if (m.interval == m.intervals_end) return false;
  if (m.t < m.interval[0]) {
    m.t = m.interval[0];
    m.prev = Prev{};
  }
  return true;
}

// A coarse step (nearest voxel); true when the ray enters fine mode at march.t.
bool coarse_step(const RayParams& p, VoxelReader& reader, const Ray& ray, March& m) {
  const Eigen::Vector3f q = ray.at(m.t);
  const int gx = floor_to_int(q.x() + 0.5f), gy = floor_to_int(q.y() + 0.5f),
            gz = floor_to_int(q.z() + 0.5f);
  int i;
  const VoxelBlock* b = reader.block_of_voxel(gx, gy, gz, i);
  if (b == nullptr || reader.min_tsdf() >= p.free_block_min) {  // nothing or free space only: skip it
    const float exit = block_exit(ray, m.t, gx >> kBlockShift, gy >> kBlockShift, gz >> kBlockShift);
    m.prev = b == nullptr ? Prev{} : Prev{Prev::kFar, exit - 0.01f * ray.t_per_vox, 1.0f};
    m.t = exit;
    if (!skip_gaps(m)) m.t = 1e30f;  // nothing farther that may hold surface
    return false;
  }
  if (!reader.observed(*b, i)) {  // an unobserved voxel next to observed ones: walk on
    m.prev = Prev{};
    m.t += 0.5f * p.trunc_vox * ray.t_per_vox;
    return false;
  }
  const float fn = tsdf_value(b->tsdf[i]);
  if (fn * p.trunc_vox <= kNearVox) return true;
  const float next = far_step(p, ray, m.prev, m.t, fn);
  m.prev = Prev{Prev::kFar, m.t, fn};
  m.t = next;
  return false;
}

Ray make_ray(const RayParams& p, float u, float v) {
  Ray ray;
  ray.o = p.origin_vox;
  ray.d = p.world_from_camera_r * Eigen::Vector3f((u - p.cx) / p.fx, (v - p.cy) / p.fy, 1.0f) * p.inv_voxel;
  ray.inv_d = ray.d.cwiseInverse();  // +-inf on an axis-parallel ray: the slab tests still hold
  ray.t_per_vox = 1.0f / ray.d.norm();
  ray.u = u;
  ray.v = v;
  return ray;
}

// Marches from m.t to the first + to - crossing before t1 (no hit past t1).
RayHit march(const RayParams& p, VoxelReader& reader, const Ray& ray, March m, float t1, bool want_normal,
             bool want_color) {
  RayHit hit;
  while (m.t <= t1) {
    if (!m.fine) {
      m.fine = coarse_step(p, reader, ray, m);
      continue;
    }
    float f;
    if (!reader.trilinear(ray.at(m.t), f)) {  // a cell at the edge of the observed region
      m.fine = false;
      m.prev = Prev{};
      m.t += kMinStepVox * ray.t_per_vox;
      continue;
    }
    if (f > 0.0f) {
      const float next = near_step(p, ray, m.prev, m.t, f);
      m.prev = Prev{Prev::kNear, m.t, f};
      m.t = next;
      m.fine = f * p.trunc_vox <= 2.0f * kNearVox;
      continue;
    }
    if (m.prev.kind == Prev::kFar) {  // a big step crossed over: trilinear at its start
      float fp;
      if (reader.trilinear(ray.at(m.prev.t), fp) && fp > 0.0f) m.prev.f = fp;
    }
    if (m.prev.kind == Prev::kNone) {  // behind a surface seen from elsewhere: walk on
      m.t += kMinStepVox * ray.t_per_vox;
      continue;
    }
    hit.depth_m = refine(reader, ray, m.prev.t, m.prev.f, m.t, f);
    shade_hit(reader, ray.at(hit.depth_m), want_normal, want_color, hit);
    return hit;
  }
  return hit;
}

}  // namespace

RayHit cast_ray(const RayParams& p, VoxelReader& reader, const TileBlocks& tile, float u, float v,
                bool want_normal, bool want_color) {
  const Ray ray = make_ray(p, u, v);
  const March m{first_entry(ray, tile, p.depth_min_m), Prev{}, false, tile.intervals, tile.intervals_end};
  return march(p, reader, ray, m, std::min(tile.far, p.depth_max_m), want_normal, want_color);
}

RayHit cast_ray_between(const RayParams& p, VoxelReader& reader, float u, float v, float t0, float t1,
                        bool want_normal, bool want_color) {
  const float interval[2] = {t0, t1};
  const Ray ray = make_ray(p, u, v);
  return march(p, reader, ray, March{t0, Prev{}, false, interval, interval + 2}, t1, want_normal, want_color);
}

RayHit cast_ray_near(const RayParams& p, VoxelReader& reader, const RayBand& band, bool want_normal,
                     bool want_color) {
  const Ray ray = make_ray(p, band.u, band.v);
  const float interval[2] = {band.t0, band.t1};
  // Fine mode from kNearVox short of the guess where the field there is
  // positive (in front of the surface); else the whole band from its start.
  March m{std::clamp(band.t_guess - kNearVox * ray.t_per_vox, band.t0, band.t1), Prev{}, true, interval, interval + 2};
  float f;
  if (!(reader.trilinear(ray.at(m.t), f) && f > 0.0f)) m = March{band.t0, Prev{}, false, interval, interval + 2};
  return march(p, reader, ray, m, band.t1, want_normal, want_color);
}

}  // namespace objscan::tsdf::detail
