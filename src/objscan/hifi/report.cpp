// report.json of the high-fidelity pipeline (the fast pipeline's report in
// pipeline/report.cpp, per stage instead of per frame).
#include <string>

#include "objscan/hifi/fragment_io.h"
#include "objscan/hifi/stages.h"

namespace objscan::hifi::detail {

using nlohmann::json;

namespace {

// A fragment's frame range: ordinals and frame indices of its first and last frame.
json frame_range(const Fragment& f) {
  return {{"fragment", f.id},
          {"frames", f.frames.size()},
          {"first_frame", f.frames.front().index},
          {"last_frame", f.frames.back().index}};
}

// Where tracking was lost (the border after that fragment has no odometry).
json tracking_losses(const HifiResult& r) {
  json out = json::array();
  for (std::size_t s = 0; s < r.fragments.size(); ++s) {
    const Fragment& f = r.fragments[s];
    if (!f.lost) continue;
    json j = {{"fragment", f.id}, {"border_to_next", s + 1 < r.fragments.size()}};
    if (f.loss) {
      j["frame"] = f.loss->frame_index;
      j["reason"] = tracking::to_string(f.loss->reason);
      j["detail"] = f.loss->detail;
    } else {
      j["reason"] = "too few frames tracked";
    }
    out.push_back(j);
  }
  return out;
}

// The fragments registration could not place: their frames are neither fused nor in the trajectory.
json unplaced(const HifiResult& r) {
  json out = json::array();
  for (std::size_t s = 0; s < r.fragments.size(); ++s) {
    if (r.placed[s]) continue;
    json j = frame_range(r.fragments[s]);
    j["why"] = s > 0 && r.fragments[s - 1].lost ? "tracking lost before it, and no accepted registration to a "
                                                  "placed fragment"
                                                : "chained only to fragments that are not placed";
    out.push_back(j);
  }
  return out;
}

}  // namespace

json make_report(const io::FrameSource& source, const HifiOptions& o, const HifiResult& r) {
  json fragments = json::array();
  std::size_t tried = 0;
  for (std::size_t s = 0; s < r.fragments.size(); ++s) {
    const Fragment& f = r.fragments[s];
    json j = fragment_json(f);
    j["placed"] = static_cast<bool>(r.placed[s]);
    fragments.push_back(j);
    tried += f.stats.loop_closures_tried;
  }
  const StageSeconds& s = r.seconds;
  const char* mesh = mesh_file_name(o, r);
  return {
      {"status", to_string(r.status)},
      {"pipeline", "hifi"},
      {"frames",
       {{"read", r.frames_read}, {"unreadable", r.frames_unreadable}, {"tracked", r.frames_tracked},
        {"in_trajectory", r.trajectory.size()}}},
      {"tracking_losses", tracking_losses(r)},
      {"unplaced", unplaced(r)},
      {"seconds",
       {{"fragments", s.fragments}, {"registration", s.registration}, {"refinement", s.refinement},
        {"integration", s.integration}, {"total", s.total}}},
      {"fragments", fragments},
      {"lost_borders", r.lost_borders},
      {"loop_closures",
       {{"in_fragments", {{"tried", tried}, {"found", r.loop_closures_found}, {"pruned", r.loop_closures_pruned}}},
        {"between_fragments", {{"registration", r.registration}, {"refinement", r.refinement}}}}},
      {"reused",
       {{"fragments", r.reused.fragments}, {"registration", r.reused.registration},
        {"refinement", r.reused.refinement}, {"integration", r.reused.integration}}},
      {"mesh",
       {{"path", mesh ? json(mesh) : json(nullptr)}, {"partial", r.status == HifiStatus::kLost},
        {"vertices", r.mesh_vertices}, {"triangles", r.mesh_triangles}}},
      {"options", options_json(o)},
      {"version", o.version},
      {"input", input_json(source)},
  };
}

}  // namespace objscan::hifi::detail
