// reconstruct() and integrate(): the commands on a Scan or a path, with the
// GIL released while they run. A progress callback, if given, is called
// with the GIL held; every callback also checks for Ctrl-C
// (PyErr_CheckSignals, on the main thread), which unwinds the pipeline and
// raises KeyboardInterrupt (outputs are atomic: an interrupted run leaves
// no mesh.ply).
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "geometry.h"
#include "kwargs.h"
#include "objscan/commands/integrate.h"
#include "objscan/commands/reconstruct.h"
#include "objscan/commands/scan.h"
#include "objscan/hifi/reconstruct.h"
#include "objscan/io/ply.h"
#include "objscan/pipeline/reconstruct.h"
#include "scan.h"

namespace objscan::python {

namespace {

namespace fs = std::filesystem;

// Thrown from a callback to unwind a command after a Python error.
struct Interrupted {};

// Runs work with the GIL released; its callbacks go through progress().
class Guarded {
 public:
  explicit Guarded(py::object callback) : callback_(std::move(callback)) {}

  // From the command, GIL released: calls the callback, checks for Ctrl-C.
  void progress(std::string_view stage, std::size_t done, std::optional<std::size_t> total) {
    py::gil_scoped_acquire gil;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (callback_ && !callback_.is_none()) callback_(py::str(std::string(stage)), done, total);
    } catch (py::error_already_set& e) {
      error_ = std::move(e);
      throw Interrupted{};
    }
  }

  template <typename F>
  auto run(F&& work) {
    try {
      py::gil_scoped_release release;
      return work();
    } catch (const Interrupted&) {
      throw std::move(*error_);
    }
  }

 private:
  py::object callback_;
  std::optional<py::error_already_set> error_;
};

// A Scan, or a path opened with the scan options among kwargs.
std::shared_ptr<ScanHandle> scan_of(py::handle scan, py::dict& kwargs, const char* function) {
  if (py::isinstance<ScanHandle>(scan)) return scan.cast<std::shared_ptr<ScanHandle>>();
  return open_scan(path_string(scan, "scan"), kwargs, function);
}

// The command's settings from kwargs, and its scan (a Scan, or a path
// opened with the scan options among kwargs); checked before any work.
template <class S>
std::shared_ptr<ScanHandle> parse(S& settings, py::handle scan, py::kwargs& kwargs, const char* function) {
  take_options(settings, S::options(), kwargs);
  auto handle = scan_of(scan, kwargs, function);
  reject_unknown(function, kwargs);
  settings.check();
  return handle;
}

// Runs work(source) on the scan from its first frame, the GIL released and
// the scan locked.
template <typename F>
auto run_on(ScanHandle& scan, Guarded& guard, F&& work) {
  return guard.run([&] {
    std::lock_guard lock(scan.mutex);
    scan.source->seek(0);
    scan.position = SIZE_MAX;  // the next read seeks
    return work(*scan.source);
  });
}

// A temporary output folder, removed with this object, where none is given.
struct OutputFolder {
  fs::path path;
  bool temporary = false;
  explicit OutputFolder(py::handle output) {
    if (!output.is_none()) {
      path = path_string(output, "output");
      return;
    }
    std::string pattern = (fs::temp_directory_path() / "objscan-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw IoError(pattern + ": cannot create a temporary folder");
    path = pattern;
    temporary = true;
  }
  ~OutputFolder() {
    std::error_code ec;
    if (temporary) fs::remove_all(path, ec);
  }
  py::object name() const { return temporary ? py::none() : py::object(py::str(path.string())); }
};

struct Reconstruction {
  std::string status;
  py::object report;
  std::shared_ptr<TriangleMesh> mesh;
  std::shared_ptr<TrajectoryData> trajectory;
  py::object output;
};

struct Integration {
  py::object report;
  std::shared_ptr<TriangleMesh> mesh;
  py::object output;
};

std::shared_ptr<TriangleMesh> read_mesh_if(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return nullptr;
  return std::make_shared<TriangleMesh>(io::read_ply_mesh(path));
}

Reconstruction reconstruct(py::handle scan_arg, py::handle output, py::object progress, py::kwargs kwargs) {
  commands::ReconstructSettings settings;
  const auto scan = parse(settings, scan_arg, kwargs, "reconstruct");
  const OutputFolder out(output);
  Guarded guard(std::move(progress));
  Reconstruction r;
  const nlohmann::json report = run_on(*scan, guard, [&](io::FrameSource& src) {
    const commands::ModeDecision mode = commands::decide_mode(settings, src);
    if (settings.pipeline == "hifi" && mode.mode == segment::ScanMode::kStationary) {
      hifi::HifiResult h = hifi::reconstruct(src, settings.hifi_options(&src), out.path,
                                             [&](std::string_view stage, std::size_t done,
                                                 std::optional<std::size_t> n) { guard.progress(stage, done, n); });
      r.status = hifi::to_string(h.status);
      r.trajectory = std::make_shared<TrajectoryData>(TrajectoryData{std::move(h.trajectory)});
      if (!settings.no_mesh) r.mesh = read_mesh_if(out.path / hifi::mesh_file_name(h.status));
      return std::move(h.report);
    }
    const pipeline::ReconstructOptions o = settings.fast_options(&src);
    const std::optional<std::size_t> total = o.max_frames ? std::optional(o.max_frames) : src.frame_count();
    pipeline::ReconstructResult f = commands::reconstruct_fast(
        settings, src, mode, out.path,
        [&](const tracking::FrameReport&, std::size_t done) { guard.progress("frames", done, total); });
    r.status = pipeline::to_string(f.status);
    r.trajectory = std::make_shared<TrajectoryData>(TrajectoryData{std::move(f.trajectory)});
    if (!f.mesh_path.empty()) r.mesh = read_mesh_if(f.mesh_path);
    return std::move(f.report);
  });
  r.report = to_python(report);
  r.output = out.name();
  return r;
}

Integration integrate(py::handle scan_arg, py::handle output, py::object progress, py::kwargs kwargs) {
  commands::IntegrateSettings settings;
  const auto scan = parse(settings, scan_arg, kwargs, "integrate");
  const fs::path mesh_path = output.is_none() ? fs::path() : fs::path(path_string(output, "output"));
  Guarded guard(std::move(progress));
  Integration r;
  commands::IntegrateResult result = run_on(*scan, guard, [&](io::FrameSource& src) {
    const std::optional<std::size_t> total =
        settings.max_frames ? std::optional(settings.max_frames) : src.frame_count();
    return commands::integrate(src, settings, mesh_path,
                               [&](std::size_t done, std::size_t) { guard.progress("frames", done, total); });
  });
  r.mesh = std::make_shared<TriangleMesh>(std::move(result.mesh));
  r.report = to_python(result.report);
  r.output = output.is_none() ? py::none() : py::object(py::str(mesh_path.string()));
  return r;
}

std::string reconstruct_doc() {
  return "reconstruct(scan, output=None, progress=None, **options) -> Reconstruction\n\n"
         "Reconstructs a scan (a Scan, or a path opened with open_scan's options) as `objscan reconstruct` does:\n"
         "the fast pipeline (frame-to-model tracking, Choi et al. 2016) or pipeline=\"hifi\" (fragments, loop\n"
         "closures, global optimisation, Choi et al. 2015). Writes mesh.ply (mesh.partial.ply when lost),\n"
         "trajectory.txt/.log and report.json into `output` (a temporary folder, removed afterwards, if None).\n"
         "progress(stage, done, total) is called as it goes. Runs without the GIL; Ctrl-C stops it\n"
         "(KeyboardInterrupt). Tracking loss is a result (status \"lost\"), not an exception.\n\n"
         "Options (the CLI's flags of the same names and defaults; lambda as lambda_):\n" +
         options_doc(commands::ReconstructSettings::options()) + "  and, with a path, open_scan's options.\n";
}

std::string integrate_doc() {
  return "integrate(scan, output=None, progress=None, **options) -> Integration\n\n"
         "Fuses a scan at known poses into a TSDF and extracts its coloured mesh, as `objscan integrate`:\n"
         "the poses option (a TUM or .log trajectory) or the scan's own ground truth. With output (a .ply)\n"
         "writes the mesh and <output>.report.json. Runs without the GIL; Ctrl-C stops it.\n\n"
         "Options (the CLI's flags of the same names and defaults):\n" +
         options_doc(commands::IntegrateSettings::options()) + "  and, with a path, open_scan's options.\n";
}

}  // namespace

void register_run(py::module_& m) {
  py::class_<Reconstruction>(m, "Reconstruction", "What reconstruct() made.")
      .def_readonly("status", &Reconstruction::status, "\"success\", \"partial\" or \"lost\" (report.json's status)")
      .def_readonly("report", &Reconstruction::report, "report.json as a dict")
      .def_readonly("mesh", &Reconstruction::mesh, "the Mesh (mesh.ply, or mesh.partial.ply when lost), or None")
      .def_readonly("trajectory", &Reconstruction::trajectory, "the Trajectory of the tracked frames")
      .def_readonly("output", &Reconstruction::output, "the output folder, or None (a temporary one, removed)")
      .def("__repr__", [](const Reconstruction& r) {
        return fmt::format("<objscan.Reconstruction: {}, {} poses>", r.status,
                           r.trajectory ? r.trajectory->poses.size() : 0);
      });
  py::class_<Integration>(m, "Integration", "What integrate() made.")
      .def_readonly("report", &Integration::report, "the report (<mesh>.report.json) as a dict")
      .def_readonly("mesh", &Integration::mesh, "the fused Mesh")
      .def_readonly("output", &Integration::output, "the mesh file written, or None");
  m.def("reconstruct", &reconstruct, py::arg("scan"), py::arg("output") = py::none(), py::arg("progress") = py::none(),
        reconstruct_doc().c_str());
  m.def("integrate", &integrate, py::arg("scan"), py::arg("output") = py::none(), py::arg("progress") = py::none(),
        integrate_doc().c_str());
}

}  // namespace objscan::python
