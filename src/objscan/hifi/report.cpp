// report.json of the high-fidelity pipeline (the fast pipeline's report in
// pipeline/report.cpp, per stage instead of per frame).
#include "objscan/hifi/fragment_io.h"
#include "objscan/hifi/stages.h"

namespace objscan::hifi::detail {

using nlohmann::json;

json make_report(const io::FrameSource& source, const HifiOptions& o, const HifiResult& r) {
  json fragments = json::array();
  std::size_t tried = 0;
  for (const Fragment& f : r.fragments) {
    fragments.push_back(fragment_json(f));
    tried += f.stats.loop_closures_tried;
  }
  const StageSeconds& s = r.seconds;
  return {
      {"status", "success"},
      {"pipeline", "hifi"},
      {"frames",
       {{"read", r.frames_read}, {"unreadable", r.frames_unreadable}, {"tracked", r.trajectory.size()}}},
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
       {{"path", o.write_mesh ? json("mesh.ply") : json(nullptr)}, {"vertices", r.mesh_vertices},
        {"triangles", r.mesh_triangles}}},
      {"options", options_json(o)},
      {"version", o.version},
      {"input", input_json(source)},
  };
}

}  // namespace objscan::hifi::detail
