// inspect_calibrate: the labelled cases the verdict's thresholds are
// calibrated on, their measures, the thresholds and the confusion matrices.
//
//   inspect_calibrate build DIR [SHARED]   make the cases in DIR/<name>/ (labels in DIR/cases.json)
//   inspect_calibrate measure DIR          inspect each case: DIR/measures.csv
//   inspect_calibrate fit DIR              thresholds from the calibration split, confusion matrices
//   inspect_calibrate ghosts FOLDER OUT.ply   a folder's mesh with its doubled samples in red
//
// Cases: synthetic scans (objscan synth's scenes, orbit path, Carmine noise,
// 320x240) reconstructed by the fast pipeline (good), the same with faults
// injected into the trajectory the frames are fused at (bad: jumps, slow
// drift, swapped segments), with tiny perturbations (good: a person would
// see nothing), with an arm fused in (bad: "hands"); real reconstructions of
// 7-Scenes redkitchen and ICL-NUIM livingroom1 (objscan's, the ground truth
// / Open3D's trajectory: good) and the same with perturbed poses (bad).
// Split: calibration = synthetic seeds 1-2, ICL-NUIM, and of 7-Scenes the
// ground truth and its three largest faults (jump6, drift10, swap20: the
// only real noisy depth, without which the limits would be set for clean
// depth alone); held out = synthetic seeds 3-4, the rest of 7-Scenes, and
// the unit tests' seed 7 (tests/inspect/inspect_cases_test.cpp).
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "inspect_cases.h"
#include "objscan/core/atomic_file.h"
#include "objscan/eval/ground_truth.h"
#include "objscan/inspect/ghosting.h"
#include "objscan/inspect/inspect.h"
#include "objscan/inspect/surface_samples.h"
#include "objscan/io/ply.h"
#include "objscan/io/trajectory_io.h"
#include "objscan/tracking/tracker.h"

namespace objscan::inspect {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::Fault;
using testing::FaultSpec;

namespace {

struct Case {
  std::string name, split, label, kind;  // split: calibration | held-out; label: good | bad
};

// The faults every reconstruction gets (bad), and perturbations too small to see (good).
struct Variant {
  std::string name, label;
  FaultSpec fault;
};
std::vector<Variant> variants() {
  const auto f = [](Fault k, double at, double t, double deg, double seg = 0.15) {
    FaultSpec s;
    s.kind = k;
    s.at = at;
    s.translation_m = t;
    s.rotation_deg = deg;
    s.segment = seg;
    return s;
  };
  return {
      {"jump3", "bad", f(Fault::kJump, 0.5, 0.03, 2.0)},       {"jump6", "bad", f(Fault::kJump, 0.3, 0.06, 4.0)},
      {"jumprot", "bad", f(Fault::kJump, 0.7, 0.01, 5.0)},     {"drift5", "bad", f(Fault::kDrift, 0.2, 0.05, 6.0)},
      {"drift10", "bad", f(Fault::kDrift, 0.5, 0.10, 10.0)},   {"swap10", "bad", f(Fault::kSwap, 0.2, 0, 0, 0.10)},
      {"swap20", "bad", f(Fault::kSwap, 0.6, 0, 0, 0.20)},     {"tinyjump", "good", f(Fault::kJump, 0.5, 0.003, 0.3)},
      {"tinydrift", "good", f(Fault::kDrift, 0.0, 0.005, 0.5)}};
}

// 7-Scenes' ground truth and largest faults calibrate (see the top of this file); the rest keep `split`.
std::string split_of(const std::string& name, const std::string& split) {
  for (const char* c : {"7scenes-groundtruth", "7scenes-jump6", "7scenes-drift10", "7scenes-swap20"})
    if (name == c) return "calibration";
  return split;
}

void add_variants(const fs::path& dir, const std::string& base, const fs::path& good, const fs::path& scan,
                  const Trajectory& t, const std::string& split, std::vector<Case>& cases, bool fused_report) {
  const Eigen::Vector3d pivot = testing::looked_at(t), up = testing::world_up(t);
  for (const Variant& v : variants()) {
    const std::string name = base + "-" + v.name;
    if (!fs::exists(dir / name / "mesh.ply"))
      testing::make_folder_with_trajectory(good, scan, testing::inject(t, v.fault, pivot, up), dir / name,
                                           tracking::default_model_options(), fused_report);
    cases.push_back({name, split_of(name, split), v.label, v.name});
    fmt::print("  {}\n", name);
    std::fflush(stdout);
  }
}

void build_synthetic(const fs::path& dir, std::vector<Case>& cases) {
  for (const std::uint64_t seed : {1, 2, 3, 4})
    for (const std::string scene : {"tabletop", "textureless"}) {
      const std::string split = seed <= 2 ? "calibration" : "held-out";
      const std::string base = fmt::format("{}-s{}", scene, seed);
      const fs::path scan = dir / (base + ".zip"), good = dir / base;
      testing::SynthScan s;
      s.scene = scene;
      s.seed = seed;
      s.frames = 240;
      if (!fs::exists(scan)) testing::write_synth_scan(scan, s);
      if (!fs::exists(good / "report.json")) testing::reconstruct_into(scan, good);
      const std::string status = json::parse(read_file(good / "report.json")).value("status", "");
      fmt::print("{}: {}\n", base, status);
      cases.push_back({base, split, status == "lost" ? "bad" : "good", "reconstruction"});
      if (status == "lost") continue;
      add_variants(dir, base, good, scan, io::read_trajectory(good / "trajectory.log"), split, cases, false);
      // An arm reaching in over a third of the scan, reconstructed as it is.
      const std::string arm = base + "-arm";
      s.arm = std::make_pair(s.frames / 3, 2 * s.frames / 3);
      if (!fs::exists(dir / (arm + ".zip"))) testing::write_synth_scan(dir / (arm + ".zip"), s);
      if (!fs::exists(dir / arm / "report.json")) testing::reconstruct_into(dir / (arm + ".zip"), dir / arm);
      cases.push_back({arm, split, "bad", "arm"});
    }
}

void build_real(const fs::path& dir, const fs::path& shared, std::vector<Case>& cases) {
  struct Real {
    std::string name, folder, split, other;  // other: a second good trajectory (ground truth or Open3D's)
  };
  for (const Real& r : {Real{"icl", "icl-nuim-livingroom1-clean", "calibration", "test_scene/trajectory.log"},
                        Real{"7scenes", "7scenes-redkitchen", "held-out", ""}}) {
    const fs::path scan = shared / r.folder;
    if (!fs::exists(scan)) {
      fmt::print("{} absent: skipped\n", scan.string());
      continue;
    }
    const fs::path good = dir / r.name;
    if (!fs::exists(good / "report.json")) testing::reconstruct_into(scan, good);
    const std::string status = json::parse(read_file(good / "report.json")).value("status", "");
    fmt::print("{}: {}\n", r.name, status);
    cases.push_back({r.name, r.split, status == "lost" ? "bad" : "good", "reconstruction"});
    const Trajectory other =
        r.other.empty() ? eval::read_trajectory_or_scan(scan) : io::read_trajectory(scan / r.other);
    const std::string name = r.name + (r.other.empty() ? "-groundtruth" : "-open3d");
    if (!fs::exists(dir / name / "mesh.ply"))
      testing::make_folder_with_trajectory(good, scan, other, dir / name, tracking::default_model_options(), true);
    cases.push_back({name, split_of(name, r.split), "good", r.other.empty() ? "ground truth" : "open3d"});
    // The faults go into objscan's trajectory, or where its tracking was lost into the other one.
    if (status == "lost")
      add_variants(dir, r.name, dir / name, scan, other, r.split, cases, true);
    else
      add_variants(dir, r.name, good, scan, io::read_trajectory(good / "trajectory.log"), r.split, cases, false);
  }
}

int build(const fs::path& dir, const fs::path& shared) {
  fs::create_directories(dir);
  std::vector<Case> cases;
  build_synthetic(dir, cases);
  build_real(dir, shared, cases);
  json j = json::array();
  for (const Case& c : cases) j.push_back({{"name", c.name}, {"split", c.split}, {"label", c.label}, {"kind", c.kind}});
  write_file_atomic(dir / "cases.json", j.dump(1) + "\n");
  fmt::print("{} cases\n", cases.size());
  return 0;
}

std::vector<Case> read_cases(const fs::path& dir) {
  std::vector<Case> out;
  for (const json& c : json::parse(read_file(dir / "cases.json")))
    out.push_back({c["name"], c["split"], c["label"], c["kind"]});
  return out;
}

// The measures the verdict checks, by name, from an inspection.json.
struct Measures {
  double within = 1, window = 1, ghosting = 0, rejected = 0, component = 1, coverage = 1, median_mm = 0;
  int pieces = 1;
  bool region = false;
  double seconds = 0, consistency_s = 0, read_mesh_s = 0, mesh_s = 0, thumbnail_ms = 0;
  std::size_t frames_read = 0;
  bool fatal = false;
};

Measures measures_of(const json& j) {
  Measures m;
  if (j["consistency"].is_object()) {
    m.within = j["consistency"]["within"];
    m.window = j["consistency"]["worst_window"]["within"];
    m.median_mm = j["consistency"]["median_mm"];
    m.frames_read = j["consistency"]["frames_fused"];
  }
  m.ghosting = j["mesh"]["ghosting"]["share"];
  m.rejected = j["tracker"]["rejected_share"];
  m.component = j["mesh"]["largest_component_share"];
  m.pieces = j["mesh"]["significant_components"];
  m.region = j["region"]["radius_m"].get<double>() > 0;
  m.coverage = j["mesh"]["coverage"]["share"];
  m.seconds = j["seconds"]["total"];
  m.consistency_s = j["seconds"]["consistency"];
  m.read_mesh_s = j["seconds"]["read_mesh"];
  m.mesh_s = j["seconds"]["mesh"];
  m.thumbnail_ms = j["thumbnail"].is_object() ? j["thumbnail"]["ms"].get<double>() : 0.0;
  for (const json& r : j["reasons"]) {
    const std::string s = r;
    if (s.rfind("tracking was lost", 0) == 0 || s.rfind("there is no mesh", 0) == 0) m.fatal = true;
  }
  return m;
}

int measure(const fs::path& dir) {
  std::ofstream csv(dir / "measures.csv");
  csv << "name,split,label,kind,within,window_within,ghosting,rejected_share,largest_component,coverage,median_mm,"
         "fatal,frames_read,consistency_s,read_mesh_s,mesh_s,thumbnail_ms,total_s,pieces,region\n";
  for (const Case& c : read_cases(dir)) {
    const Inspection r = inspect(dir / c.name, InspectOptions{});
    const Measures m = measures_of(json::parse(read_file(dir / c.name / kInspectionFile)));
    csv << fmt::format(
        "{},{},{},{},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.2f},{},{},{:.3f},{:.3f},{:.3f},{:.1f},{:.3f},{},{}\n",
        c.name, c.split, c.label, c.kind, m.within, m.window, m.ghosting, m.rejected, m.component, m.coverage,
        m.median_mm, m.fatal ? 1 : 0, m.frames_read, m.consistency_s, m.read_mesh_s, m.mesh_s, m.thumbnail_ms,
        m.seconds, m.pieces, m.region ? 1 : 0);
    fmt::print("{:28} {:11} {:4}  {}\n", c.name, c.split, c.label, summary_line(r));
    std::fflush(stdout);
  }
  return 0;
}

int ghosts(const std::string& folder, const std::string& out) {
  TriangleMesh m = io::read_ply_mesh(fs::path(folder) / "mesh.ply");
  const auto samples = sample_vertices(m, 20000);
  const Ghosting g = measure_ghosting(m, samples);
  m.colors.assign(m.vertices.size(), Rgb8{200, 200, 200});
  for (const auto v : g.doubled_vertices) m.colors[v] = Rgb8{255, 0, 0};
  io::write_ply(out, m);
  fmt::print("{} of {} samples doubled ({:.1f}%)\n", g.doubled, g.samples, 100.0 * g.share());
  return 0;
}

}  // namespace

int fit(const fs::path& dir);

}  // namespace objscan::inspect

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  const std::string cmd = argc > 1 ? argv[1] : "";
  try {
    if (cmd == "build" && (argc == 3 || argc == 4))
      return objscan::inspect::build(argv[2], argc == 4 ? fs::path(argv[3]) : fs::path("/work/shared/data"));
    if (cmd == "measure" && argc == 3) return objscan::inspect::measure(argv[2]);
    if (cmd == "fit" && argc == 3) return objscan::inspect::fit(argv[2]);
    if (cmd == "ghosts" && argc == 4) return objscan::inspect::ghosts(argv[2], argv[3]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "inspect_calibrate: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr, "usage: inspect_calibrate build DIR [SHARED] | measure DIR | fit DIR | ghosts FOLDER OUT.ply\n");
  return 2;
}

namespace objscan::inspect {

// Reads measures.csv back.
struct Row {
  std::string name, split, label;
  double within, window, ghosting, rejected, component, coverage;
  bool fatal;
  int pieces;
  bool region;
};

static std::vector<Row> read_rows(const fs::path& dir) {
  std::ifstream in(dir / "measures.csv");
  std::string line;
  std::getline(in, line);
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> c;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) c.push_back(x);
    rows.push_back({c[0], c[1], c[2], std::stod(c[4]), std::stod(c[5]), std::stod(c[6]), std::stod(c[7]),
                    std::stod(c[8]), std::stod(c[9]), c[11] == "1", std::stoi(c[18]), c[19] == "1"});
  }
  return rows;
}

// The verdict of a row under thresholds t (the rules of inspect.cpp's judge()).
static bool rejects(const Row& r, const VerdictThresholds& t) {
  return r.fatal || r.within < t.min_within || r.window < t.min_window_within || r.ghosting > t.max_ghosting ||
         r.rejected > t.max_rejected_share || r.component < t.min_largest_component ||
         (r.region && t.max_extra_pieces >= 0 && r.pieces - 1 > t.max_extra_pieces) ||
         (t.min_coverage > 0 && r.coverage < t.min_coverage);
}

// The most lenient limit that keeps every calibration good case at least `margin` of the way (in the verdict's
// ratio) from failing, for a share that must stay above it ("at least") or below it.
static double at_least_limit(double worst_good, double margin) { return 1.0 - (1.0 - worst_good) * (1.0 + margin); }
static double at_most_limit(double worst_good, double margin, double floor) {
  return std::max(floor, worst_good * (1.0 + margin));
}

int fit(const fs::path& dir) {
  const std::vector<Row> rows = read_rows(dir);
  VerdictThresholds t;
  double within = 1, window = 1, ghost = 0, component = 1;
  int extra_pieces = 0;
  for (const Row& r : rows) {
    if (r.split != "calibration" || r.label != "good") continue;
    if (r.region) extra_pieces = std::max(extra_pieces, r.pieces - 1);
    within = std::min(within, r.within);
    window = std::min(window, r.window);
    ghost = std::max(ghost, r.ghosting);
    component = std::min(component, r.component);
  }
  const double margin = 0.25;
  t.min_within = at_least_limit(within, margin);
  t.min_window_within = at_least_limit(window, margin);
  t.max_ghosting = at_most_limit(ghost, margin, 0.01);
  t.min_largest_component = std::min(0.5, at_least_limit(component, margin));
  t.max_extra_pieces = extra_pieces;
  fmt::print("worst calibration good case: within {:.4f}, window {:.4f}, ghosting {:.4f}, component {:.4f}\n", within,
             window, ghost, component);
  fmt::print(
      "thresholds (margin {:.0f}%): min_within {:.3f}, min_window_within {:.3f}, max_ghosting {:.3f}, "
      "min_largest_component {:.3f}, max_extra_pieces {}, max_rejected_share {:.2f} (not fitted)\n",
      100 * margin, t.min_within, t.min_window_within, t.max_ghosting, t.min_largest_component, t.max_extra_pieces,
      t.max_rejected_share);
  const VerdictThresholds defaults;
  for (const auto& [title, th] :
       {std::pair<std::string, VerdictThresholds>{"fitted", t}, {"defaults (options.h)", defaults}})
    for (const std::string split : {"calibration", "held-out"}) {
      int gg = 0, gb = 0, bg = 0, bb = 0;  // label -> verdict (g accept, b reject)
      std::vector<std::string> wrong;
      for (const Row& r : rows) {
        if (r.split != split) continue;
        const bool rej = rejects(r, th);
        if (r.label == "good")
          (rej ? gb : gg)++;
        else
          (rej ? bb : bg)++;
        if (rej != (r.label == "bad")) wrong.push_back(r.name);
      }
      fmt::print("{} thresholds, {} cases: good accepted {} / rejected {}; bad rejected {} / accepted {}{}\n", title,
                 split, gg, gb, bb, bg, wrong.empty() ? "" : fmt::format(" (wrong: {})", fmt::join(wrong, ", ")));
    }
  return 0;
}

}  // namespace objscan::inspect
