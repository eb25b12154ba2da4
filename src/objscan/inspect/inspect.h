// Automatic quality inspection of a reconstruction, without ground truth:
// what the paper's authors did by eye for 812 models ("qualitatively
// inspected and low-quality reconstructions were removed. 398 models
// passed", Choi et al. 2016, sec. 4). From a reconstruction folder (fast or
// hifi pipeline: report.json, trajectory.log/.txt, mesh.ply or
// mesh.partial.ply, frames.csv) and the scan it names:
//   - consistency of the frames with the model, by time (consistency_profile.h);
//   - the tracker's own signals (tracker_signals.h);
//   - the mesh: components, holes, area (mesh_topology.h), doubled
//     surfaces (ghosting.h), the share seen from enough directions (coverage.h);
//   - a verdict, score and reasons (verdict.h) against calibrated thresholds
//     (options.h), and a thumbnail (thumbnail.h).
// Outputs in the folder, each written atomically: inspection.json (every
// measure, check and the verdict) and thumbnail.png.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "objscan/core/camera.h"
#include "objscan/inspect/consistency_profile.h"
#include "objscan/inspect/coverage.h"
#include "objscan/inspect/ghosting.h"
#include "objscan/inspect/mesh_topology.h"
#include "objscan/inspect/options.h"
#include "objscan/inspect/region.h"
#include "objscan/inspect/thumbnail.h"
#include "objscan/inspect/tracker_signals.h"
#include "objscan/inspect/verdict.h"

namespace objscan::inspect {

inline constexpr const char* kInspectionFile = "inspection.json";
inline constexpr const char* kThumbnailFile = "thumbnail.png";

// The files of a reconstruction folder.
struct ReconstructionFolder {
  std::filesystem::path dir;
  nlohmann::json report;             // report.json
  std::filesystem::path mesh;        // mesh.ply, else mesh.partial.ply; empty if neither
  bool partial_mesh = false;         // the mesh is mesh.partial.ply
  std::filesystem::path trajectory;  // trajectory.log, else trajectory.txt; empty if neither
  std::filesystem::path frame_log;   // frames.csv (may not exist)
};

// Throws IoError if dir or its report.json is missing, FormatError if the report is not JSON.
ReconstructionFolder read_folder(const std::filesystem::path& dir);

// The camera the report says the reconstruction used (input.camera), if it says.
std::optional<PinholeCamera> report_camera(const ReconstructionFolder& folder);

// The scan a report names (input.path) and its camera (input.camera), for
// consistency. `scan` overrides the path.
struct ScanInput {
  std::filesystem::path path;
  std::optional<PinholeCamera> camera;  // as the reconstruction used it
  std::optional<double> depth_scale_per_m;
  io::FrameSelection frames;  // the reconstruction's selection
};
// Throws FormatError naming report.json when it names no scan and `scan` is not given.
ScanInput scan_input(const ReconstructionFolder& folder, const std::optional<std::filesystem::path>& scan);

struct Inspection {
  ReconstructionFolder folder;
  std::string scan;  // the scan measured (empty without consistency)
  TrackerSignals tracker;
  std::optional<ConsistencyProfile> consistency;
  Region region;                   // the part of the mesh measured (region.h)
  std::size_t mesh_triangles = 0;  // the whole mesh's (topology: the region's)
  MeshTopology topology;
  Ghosting ghosting;
  Coverage coverage;
  Verdict verdict;
  std::optional<ThumbnailView> view;  // where the thumbnail was taken from
  bool thumbnail_written = false;
  double seconds_read_mesh = 0.0;    // reading mesh.ply
  double seconds_mesh = 0.0;         // the mesh's measures (region, topology, ghosting, coverage)
  double seconds_consistency = 0.0;  // reading and fusing the frames
  double thumbnail_ms = 0.0;         // choosing the view, rendering and writing thumbnail.png
  double seconds_total = 0.0;
};

// Inspects a reconstruction folder and writes inspection.json (and
// thumbnail.png) into it. Throws IoError / FormatError for a folder that is
// not a reconstruction (no report.json), an unreadable mesh or trajectory,
// or (with measure_consistency) a scan that cannot be opened.
Inspection inspect(const std::filesystem::path& dir, const InspectOptions& options,
                   const std::optional<std::filesystem::path>& scan = std::nullopt);

// The checks and verdict from the measures (inspect() calls it).
Verdict judge(const Inspection& inspection, const InspectOptions& options);

nlohmann::json to_json(const Inspection& inspection, const InspectOptions& options);
// One line: the verdict, the score and the measures (or reasons).
std::string summary_line(const Inspection& inspection);

}  // namespace objscan::inspect
