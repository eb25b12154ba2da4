// open_scan(path, **options) -> Scan: len, iteration and indexing give
// Frames whose depth (float32 metres, H x W) and colour (uint8 H x W x 3)
// are NumPy views of the decoded images; info() is `objscan info --json`.
// Decoding releases the GIL.
#include "objscan/commands/scan.h"

#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <pybind11/stl.h>

#include "arrays.h"
#include "bindings.h"
#include "kwargs.h"
#include "objscan/io/scan_summary.h"
#include "scan.h"

namespace objscan::python {

namespace {

struct FrameData {
  RgbdFrame frame;
  PinholeCamera camera;
};

py::dict intrinsics_dict(const PinholeCamera& c) {
  py::dict d;
  d["fx"] = c.fx;
  d["fy"] = c.fy;
  d["cx"] = c.cx;
  d["cy"] = c.cy;
  d["width"] = c.width;
  d["height"] = c.height;
  return d;
}

py::array matrix_4x4(const Eigen::Matrix4d& m) {
  py::array_t<double> out({std::size_t{4}, std::size_t{4}});
  auto a = out.mutable_unchecked<2>();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) a(r, c) = m(r, c);
  return out;
}

// The frame at `position`, or none at the end. A bad frame is an
// objscan.FormatError naming it when `raise_bad`, else a warning and the next one.
std::shared_ptr<FrameData> read_at(ScanHandle& scan, std::size_t& position, bool raise_bad) {
  for (;;) {
    auto data = std::make_shared<FrameData>();
    io::FrameStatus status;
    std::string message;
    {
      py::gil_scoped_release release;
      std::lock_guard lock(scan.mutex);
      if (scan.position != position) scan.source->seek(position);
      status = scan.source->next(data->frame);
      scan.position = position + 1;
      message = scan.source->message();
      data->camera = scan.source->camera();
    }
    ++position;
    if (status == io::FrameStatus::kEnd) return nullptr;
    if (status == io::FrameStatus::kOk) return data;
    if (raise_bad) throw FormatError(message);
    if (PyErr_WarnEx(PyExc_RuntimeWarning, message.c_str(), 1) < 0) throw py::error_already_set();
  }
}

struct ScanIterator {
  std::shared_ptr<ScanHandle> scan;
  std::size_t position = 0;
};

std::size_t frame_count(const ScanHandle& s) { return s.source->frame_count().value_or(0); }

std::string scan_doc() {
  return "Opens a scan (any format `objscan info` reads: Redwood zip or folder, TUM, 7-Scenes, Open3D,\n"
         "RealSense .bag, ElasticFusion .klg, ScanNet .sens, OpenNI2 .oni) without decoding it.\n\n"
         "Options (the CLI's flags of the same names):\n" +
         options_doc(commands::ScanSettings::options()) +
         "\nReturns a Scan: len(scan), iteration and scan[i] give Frames (decoded then).";
}

void register_frame(py::module_& m) {
  py::class_<FrameData, std::shared_ptr<FrameData>>(m, "Frame",
                                                    R"(One RGB-D frame: depth and colour as NumPy views of the
decoded images (no copy), its intrinsics, frame number, capture time and
ground-truth pose where the scan has one.)")
      .def_property_readonly(
          "depth",
          [](py::object self) {
            const ImageF& d = self.cast<const FrameData&>().frame.depth_m;
            return view_2d(d.data(), static_cast<std::size_t>(d.height()), static_cast<std::size_t>(d.width()),
                           static_cast<std::size_t>(d.stride()) * sizeof(float), self);
          },
          "float32 array (height, width): depth along the optical axis, metres; 0 = no depth")
      .def_property_readonly(
          "color",
          [](py::object self) {
            const ImageRgb8& c = self.cast<const FrameData&>().frame.color;
            return view_3d(reinterpret_cast<const std::uint8_t*>(c.data()), static_cast<std::size_t>(c.height()),
                           static_cast<std::size_t>(c.width()), 3, static_cast<std::size_t>(c.stride()) * 3, self);
          },
          "uint8 array (height, width, 3): RGB at the depth image's size")
      .def_property_readonly(
          "intrinsics", [](const FrameData& f) { return intrinsics_dict(f.camera); },
          "dict: fx, fy, cx, cy (pixels), width, height of the depth camera")
      .def_property_readonly(
          "index", [](const FrameData& f) { return f.frame.index; }, "the scan's own frame number")
      .def_property_readonly(
          "timestamp", [](const FrameData& f) { return f.frame.timestamp_s; },
          "capture time, seconds (0 where the format has none)")
      .def_property_readonly(
          "ground_truth",
          [](const FrameData& f) -> py::object {
            if (!f.frame.world_from_camera_gt) return py::none();
            return matrix_4x4(f.frame.world_from_camera_gt->matrix());
          },
          "float64 array (4, 4): the ground-truth world_from_camera pose, or None")
      .def("__repr__", [](const FrameData& f) {
        return fmt::format("<objscan.Frame {}: {}x{}, t = {:.3f} s>", f.frame.index, f.frame.depth_m.width(),
                           f.frame.depth_m.height(), f.frame.timestamp_s);
      });
}

void register_scan_class(py::module_& m) {
  py::class_<ScanIterator>(m, "ScanIterator", "Iterates over a scan's frames (Scan.__iter__).")
      .def("__iter__", [](ScanIterator& it) -> ScanIterator& { return it; })
      .def("__next__", [](ScanIterator& it) {
        auto f = read_at(*it.scan, it.position, false);
        if (!f) throw py::stop_iteration();
        return f;
      });

  py::class_<ScanHandle, std::shared_ptr<ScanHandle>>(m, "Scan",
                                                      R"(An open scan (open_scan). len(scan) frames; iterating
decodes them in order (a frame that cannot be read is skipped with a
RuntimeWarning naming it); scan[i] decodes the i-th (objscan.FormatError if
it cannot be read).)")
      .def("__len__", &frame_count, "The number of frames (those selected by stride/first/last).")
      .def(
          "__iter__",
          [](std::shared_ptr<ScanHandle> s) {
            return ScanIterator{std::move(s), 0};
          },
          "Iterates over the frames, decoding each as it comes.")
      .def(
          "__getitem__",
          [](ScanHandle& s, std::int64_t i) {
            const auto n = static_cast<std::int64_t>(frame_count(s));
            if (i < 0) i += n;
            if (i < 0 || i >= n) throw py::index_error(fmt::format("frame position {} of a scan of {} frames", i, n));
            std::size_t position = static_cast<std::size_t>(i);
            return read_at(s, position, true);
          },
          py::arg("position"), "The frame at this position (0 = the first selected; negative counts from the end).")
      .def_property_readonly(
          "path", [](const ScanHandle& s) { return s.source->path().string(); }, "the path the scan was opened from")
      .def_property_readonly(
          "format", [](const ScanHandle& s) { return std::string(s.source->format_name()); },
          "the layout: redwood-zip, redwood-folder, tum, 7scenes, open3d, realsense-bag, klg, sens, oni")
      .def_property_readonly(
          "intrinsics", [](const ScanHandle& s) { return intrinsics_dict(s.source->camera()); },
          "dict: fx, fy, cx, cy (pixels), width, height of the depth camera")
      .def_property_readonly(
          "depth_scale", [](const ScanHandle& s) { return s.source->depth_scale_per_m(); },
          "raw depth units per metre in use")
      .def_property_readonly(
          "has_ground_truth", [](const ScanHandle& s) { return s.source->has_ground_truth(); },
          "whether frames carry ground-truth poses")
      .def_property_readonly(
          "has_timestamps", [](const ScanHandle& s) { return s.source->has_timestamps(); },
          "whether frames carry capture times")
      .def_property_readonly(
          "color_registered", [](const ScanHandle& s) { return s.source->color_registered(); },
          "whether colour pixel (u, v) sees what depth pixel (u, v) sees (false for raw Kinect v1, RealSense, ScanNet; "
          "the pipelines register it)")
      .def(
          "info",
          [](ScanHandle& s, std::size_t max_frames) {
            io::ScanSummary summary;
            {
              py::gil_scoped_release release;
              std::lock_guard lock(s.mutex);
              s.source->seek(0);
              io::ScanSummaryOptions o;
              o.max_frames = max_frames;
              summary = io::summarize_scan(*s.source, o);
              s.position = SIZE_MAX;  // unknown: the next read seeks
            }
            return to_python(commands::scan_summary_json(summary));
          },
          py::arg("max_frames") = 0,
          "What `objscan info --json` prints, as a dict: format, frames (read, bad, missing), camera, depth scale, "
          "timestamps, depth statistics, ground truth. Reads every frame (at most max_frames; 0 = all).")
      .def("__repr__", [](const ScanHandle& s) {
        return fmt::format("<objscan.Scan {} ({}, {} frames)>", s.source->path().string(), s.source->format_name(),
                           frame_count(s));
      });
}

}  // namespace

std::shared_ptr<ScanHandle> open_scan(const std::string& path, py::dict kwargs, const char* function) {
  commands::ScanSettings settings;
  take_options(settings, commands::ScanSettings::options(), kwargs);
  reject_unknown(function, kwargs);
  const io::SourceOptions options = settings.source_options();
  auto scan = std::make_shared<ScanHandle>();
  py::gil_scoped_release release;
  scan->source = io::open_frame_source(path, options);
  return scan;
}

void register_scan(py::module_& m) {
  register_frame(m);
  register_scan_class(m);
  m.def(
      "open_scan",
      [](py::handle path, py::kwargs kwargs) { return open_scan(path_string(path, "path"), kwargs, "open_scan"); },
      py::arg("path"), scan_doc().c_str());
}

}  // namespace objscan::python
