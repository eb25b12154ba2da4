// Registration benchmarks. With OBJSCAN_REG_BENCH_DIR set (bench/open3d_registration.py
// writes it), the pair in that folder: source/target_down.ply (voxel-downsampled,
// with normals: the input of FPFH, RANSAC, FGR, ICP), source/target_raw.ply
// (colored ICP input), params.txt ("voxel fpfh_radius fpfh_max_nn ransac_distance
// icp_distance"), gt.txt (target_from_source, 4x4) and init.txt (the ICP start).
// Otherwise a synth tabletop pair (written out with OBJSCAN_REG_WRITE_PAIR=dir). Counters: rotation / translation error
// against gt.txt (deg, cm), fitness, RANSAC draws.
//
//   BM_Fpfh                  features of both clouds
//   BM_Match                 mutual nearest-neighbour feature matching (part of BM_Ransac)
//   BM_Ransac/<open3d>       feature matching + RANSAC (1: Open3D's termination, no refit)
//   BM_Fgr                   feature matching + tuple test + FGR
//   BM_Icp/<method>          0 point-to-point, 1 point-to-plane, 2 colored (down clouds, from init)
//   BM_ColoredIcpMultiScale  raw clouds, voxels 4, 2, 1 cm, 50/30/14 iterations (Open3D tutorial)
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include "objscan/io/ply.h"
#include "objscan/io/trajectory_io.h"
#include "objscan/registration/cloud_ops.h"
#include "objscan/registration/fgr.h"
#include "objscan/registration/fpfh.h"
#include "objscan/registration/icp.h"
#include "objscan/registration/matching.h"
#include "objscan/registration/multiscale.h"
#include "objscan/registration/normals.h"
#include "objscan/registration/ransac.h"
#include "objscan/synth/sample.h"
#include "objscan/synth/scenes.h"

namespace objscan::registration {
namespace {

namespace fs = std::filesystem;

struct Pair {
  PointCloud source_raw, target_raw, source, target;
  double voxel = 0.05, fpfh_radius = 0.25, ransac_distance = 0.075, icp_distance = 0.05;
  int fpfh_max_nn = 100;
  Pose gt = Pose::Identity(), init = Pose::Identity();
  Eigen::MatrixXf fs, ft;
};

PointCloud with_normals(PointCloud c, double radius, const Eigen::Vector3d& view) {
  NormalOptions no;
  no.radius = radius;
  no.viewpoint = view;
  no.orientation = NormalOrientation::kTowardsViewpoint;
  estimate_normals(c, no);
  return c;
}

// A synth tabletop pair: two independent samples of the scene, each cropped
// to one side (overlap: the middle 0.7 m), 1 mm noise, the target moved.
void synth_pair(Pair& p) {
  const synth::Scene scene = synth::make_scene("tabletop");
  const Eigen::Vector3d c = scene.center();
  std::mt19937_64 rng(1);
  std::normal_distribution<float> noise(0.0f, 0.001f);
  p.voxel = 0.02, p.fpfh_radius = 0.1, p.ransac_distance = 0.03, p.icp_distance = 0.05;
  Vector6d xi;
  xi << 0.3, -0.8, 1.2, 0.2, -0.1, 0.3;
  p.gt = se3_exp(xi);
  Vector6d d;
  d << 0.02, -0.015, 0.01, 0.02, -0.01, 0.01;
  p.init = se3_exp(d) * p.gt;
  const auto crop = [&](const PointCloud& in, double sign) {
    std::vector<std::uint32_t> keep;
    for (std::uint32_t i = 0; i < in.points.size(); ++i)
      if (sign * (in.points[i].x() - c.x()) <= 0.35) keep.push_back(i);
    PointCloud out = select(in, keep);
    for (auto& q : out.points) q += Eigen::Vector3f(noise(rng), noise(rng), noise(rng));
    return out;
  };
  const Eigen::Vector3d view = c + Eigen::Vector3d(0, 0, 1.5);
  p.source_raw = with_normals(crop(synth::sample_surface(scene, 80000, 1), 1.0), 0.01, view);
  p.target_raw = transformed(with_normals(crop(synth::sample_surface(scene, 80000, 2), -1.0), 0.01, view), p.gt);
  p.source = with_normals(voxel_downsample(p.source_raw, p.voxel), 2 * p.voxel, view);
  p.target = with_normals(voxel_downsample(p.target_raw, p.voxel), 2 * p.voxel, p.gt * view);
}

// With OBJSCAN_REG_WRITE_PAIR=dir, writes the synth pair there before main
// (source_raw.ply, target_raw.ply, gt.txt) for the peer script.
const bool kPairWritten = [] {
  const char* dir = std::getenv("OBJSCAN_REG_WRITE_PAIR");
  if (!dir) return false;
  Pair p;
  synth_pair(p);
  io::write_ply(fs::path(dir) / "source_raw.ply", p.source_raw);
  io::write_ply(fs::path(dir) / "target_raw.ply", p.target_raw);
  std::ofstream(fs::path(dir) / "gt.txt") << p.gt.matrix() << "\n";
  return true;
}();

const Pair& pair() {
  static const Pair p = [] {
    Pair q;
    if (const char* dir = std::getenv("OBJSCAN_REG_BENCH_DIR")) {
      const fs::path d(dir);
      q.source = io::read_ply_point_cloud(d / "source_down.ply");
      q.target = io::read_ply_point_cloud(d / "target_down.ply");
      q.source_raw = io::read_ply_point_cloud(d / "source_raw.ply");
      q.target_raw = io::read_ply_point_cloud(d / "target_raw.ply");
      std::ifstream in(d / "params.txt");
      in >> q.voxel >> q.fpfh_radius >> q.fpfh_max_nn >> q.ransac_distance >> q.icp_distance;
      q.gt = io::read_matrix_pose(d / "gt.txt");
      q.init = io::read_matrix_pose(d / "init.txt");
    } else {
      synth_pair(q);
    }
    FpfhOptions fo{q.fpfh_radius, q.fpfh_max_nn};
    q.fs = compute_fpfh(q.source, fo);
    q.ft = compute_fpfh(q.target, fo);
    // For the peer script's check that the histograms equal Open3D's: 33 x n float32, column-major.
    if (const char* dump = std::getenv("OBJSCAN_REG_DUMP_FPFH")) {
      std::ofstream out(dump, std::ios::binary);
      out.write(reinterpret_cast<const char*>(q.fs.data()), static_cast<std::streamsize>(q.fs.size() * sizeof(float)));
    }
    return q;
  }();
  return p;
}

void report(benchmark::State& state, const RegistrationResult& r) {
  const Pair& p = pair();
  state.counters["rot_err_deg"] = rotation_distance(r.target_from_source, p.gt) * 180.0 / std::numbers::pi;
  state.counters["t_err_cm"] = translation_distance(r.target_from_source, p.gt) * 100.0;
  state.counters["fitness"] = r.fitness;
  state.counters["rmse_cm"] = r.inlier_rmse * 100.0;
  state.counters["iterations"] = r.iterations;
  state.counters["points"] = static_cast<double>(p.source.points.size() + p.target.points.size()) / 2.0;
}

void BM_Fpfh(benchmark::State& state) {
  const Pair& p = pair();
  const FpfhOptions fo{p.fpfh_radius, p.fpfh_max_nn};
  for (auto _ : state) {
    benchmark::DoNotOptimize(compute_fpfh(p.source, fo));
    benchmark::DoNotOptimize(compute_fpfh(p.target, fo));
  }
  state.counters["points"] = static_cast<double>(p.source.points.size() + p.target.points.size()) / 2.0;
}

void BM_Match(benchmark::State& state) {
  const Pair& p = pair();
  std::size_t n = 0;
  for (auto _ : state) n = match_features(p.fs, p.ft, true, 9).size();
  state.counters["correspondences"] = static_cast<double>(n);
}

void BM_Ransac(benchmark::State& state) {
  const Pair& p = pair();
  RansacOptions o;
  o.max_correspondence_distance = p.ransac_distance;
  if (state.range(0) == 1) o.open3d_termination = true, o.refine_iterations = 0;
  RegistrationResult r;
  for (auto _ : state) r = ransac_on_features(p.source, p.target, p.fs, p.ft, o);
  report(state, r);
}

void BM_Fgr(benchmark::State& state) {
  const Pair& p = pair();
  FgrOptions o;
  o.max_correspondence_distance = p.ransac_distance;
  RegistrationResult r;
  for (auto _ : state) r = fgr_on_features(p.source, p.target, p.fs, p.ft, o);
  report(state, r);
}

void BM_Icp(benchmark::State& state) {
  const Pair& p = pair();
  IcpOptions o;
  o.method = static_cast<IcpMethod>(state.range(0));
  o.max_correspondence_distance = p.icp_distance;
  RegistrationResult r;
  for (auto _ : state) r = icp(p.source, p.target, p.init, o);
  report(state, r);
}

void BM_ColoredIcpMultiScale(benchmark::State& state) {
  const Pair& p = pair();
  MultiScaleIcpOptions o;
  o.icp.method = IcpMethod::kColored;
  RegistrationResult r;
  for (auto _ : state) r = multi_scale_icp(p.source_raw, p.target_raw, p.init, o);
  report(state, r);
}

BENCHMARK(BM_Fpfh)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Match)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Ransac)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Fgr)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Icp)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ColoredIcpMultiScale)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace objscan::registration
