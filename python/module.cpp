// `import objscan`: objscan's commands for Python, over the library's public
// headers (objscan/commands/, io/, eval/): open_scan, reconstruct, integrate,
// eval_traj, eval_mesh, meshes, point clouds and trajectories as NumPy
// arrays. docs/python.md walks through it.
#include "bindings.h"
#include "objscan/commands/reconstruct.h"

PYBIND11_MODULE(objscan, m) {
  m.doc() = R"(objscan: RGB-D object scans to 3D models (Choi, Zhou, Miller, Koltun 2016).

  scan = objscan.open_scan("scan.zip")          # any format objscan reads
  frame = scan[0]                                # frame.depth (m), frame.color (RGB) as NumPy arrays
  result = objscan.reconstruct(scan, "out")      # the fast pipeline; pipeline="hifi" for Choi 2015
  errors = objscan.eval_traj(scan, result.trajectory)

Options are keyword arguments named and defaulted as the CLI's flags
(`objscan <command> --help`); objscan's errors are objscan.Error
(IoError, FormatError, InvalidArgument) with the CLI's messages.)";
  m.attr("__version__") = objscan::commands::version();
  objscan::python::register_errors(m);
  objscan::python::register_geometry(m);
  objscan::python::register_scan(m);
  objscan::python::register_run(m);
  objscan::python::register_evaluate(m);
}
