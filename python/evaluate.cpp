// eval_traj() and eval_mesh(): `objscan eval traj|mesh --json` as dicts.
#include "objscan/commands/evaluate.h"

#include <memory>
#include <string>

#include <fmt/format.h>

#include "bindings.h"
#include "geometry.h"
#include "kwargs.h"
#include "objscan/eval/ground_truth.h"
#include "scan.h"

namespace objscan::python {

namespace {

// A trajectory argument: a Trajectory, a Scan (its ground truth) or a path
// (a trajectory file or a scan); its name for the report.
std::pair<Trajectory, std::string> trajectory_of(py::handle v, const char* what) {
  if (py::isinstance<TrajectoryData>(v)) return {v.cast<const TrajectoryData&>().poses, std::string("<trajectory>")};
  std::string path =
      py::isinstance<ScanHandle>(v) ? v.cast<const ScanHandle&>().source->path().string() : path_string(v, what);
  py::gil_scoped_release release;
  return {eval::read_trajectory_or_scan(path), path};
}

py::object eval_traj(py::handle gt, py::handle est, py::kwargs kwargs) {
  commands::TrajEvalSettings settings;
  take_options(settings, commands::TrajEvalSettings::options(), kwargs);
  reject_unknown("eval_traj", kwargs);
  auto [gt_traj, gt_name] = trajectory_of(gt, "gt");
  auto [est_traj, est_name] = trajectory_of(est, "est");
  nlohmann::json report;
  {
    py::gil_scoped_release release;
    report =
        commands::evaluate_trajectories(std::move(gt_traj), std::move(est_traj), gt_name, est_name, settings).report;
  }
  return to_python(report);
}

py::object eval_mesh(py::handle ref, py::handle est, py::kwargs kwargs) {
  commands::MeshEvalSettings settings;
  take_options(settings, commands::MeshEvalSettings::options(), kwargs);
  reject_unknown("eval_mesh", kwargs);
  const std::string ref_path = path_string(ref, "ref"), est_path = path_string(est, "est");
  nlohmann::json report;
  {
    py::gil_scoped_release release;
    report = commands::evaluate_mesh_files(ref_path, est_path, settings).report;
  }
  return to_python(report);
}

}  // namespace

void register_evaluate(py::module_& m) {
  m.def("eval_traj", &eval_traj, py::arg("gt"), py::arg("est"),
        ("eval_traj(gt, est, **options) -> dict\n\n"
         "ATE and RPE of an estimated trajectory against ground truth (TUM conventions), as `objscan eval traj\n"
         "--json`. gt and est: Trajectory objects, Scans (their ground truth) or paths (TUM or .log files,\n"
         "or scans with ground truth).\n\nOptions (the CLI's flags of the same names and defaults):\n" +
         options_doc(commands::TrajEvalSettings::options()))
            .c_str());
  m.def("eval_mesh", &eval_mesh, py::arg("ref"), py::arg("est"),
        ("eval_mesh(ref, est, **options) -> dict\n\n"
         "Accuracy, completeness, precision, recall and F-score of a mesh against a reference, as `objscan\n"
         "eval mesh --json`. ref: a PLY path or \"synth:<scene>\"; est: a PLY path.\n\n"
         "Options (the CLI's flags of the same names and defaults):\n" +
         options_doc(commands::MeshEvalSettings::options()))
            .c_str());
}

}  // namespace objscan::python
