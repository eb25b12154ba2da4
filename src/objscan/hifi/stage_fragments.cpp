// Stage 1 driver: fragments one after the other, each reused if its files
// match (fragment_io.h), else made (fragment.h) and written.
#include <chrono>

#include "objscan/hifi/digest.h"
#include "objscan/hifi/fragment_io.h"
#include "objscan/hifi/frame_cursor.h"
#include "objscan/hifi/stages.h"
#include "objscan/pipeline/report.h"

namespace objscan::hifi::detail {

namespace fs = std::filesystem;

nlohmann::json input_json(const io::FrameSource& s) {
  return {{"path", s.path().string()},
          {"format", s.format_name()},
          {"camera", s.camera().to_string()},
          {"camera_origin", s.camera_origin()},
          {"depth_scale_per_m", s.depth_scale_per_m()},
          {"frame_count", s.frame_count() ? nlohmann::json(*s.frame_count()) : nlohmann::json(nullptr)},
          {"has_ground_truth", s.has_ground_truth()},
          {"frames", pipeline::frame_selection_json(s.selection())}};  // in the digest: another subset, another scan
}

std::vector<std::string> run_fragments(io::FrameSource& source, const HifiOptions& o, const fs::path& outdir,
                                       const std::string& input_digest, const StageCallback& cb, HifiResult& r) {
  const std::string options_text = fragment_options_json(o).dump();
  const std::size_t count = static_cast<std::size_t>(o.fragment.frames_per_fragment);
  FrameCursor cursor(source, o.max_frames);
  std::vector<std::string> digests;
  std::size_t begin = 0;
  for (int id = 0;;) {
    cursor.drop_before(begin);
    const std::string d = digest(input_digest + options_text + std::to_string(id) + "@" + std::to_string(begin));
    bool reached_end = false;
    Fragment f;
    std::optional<StoredFragment> stored;
    if (o.resume) stored = read_fragment(outdir, id, d);
    if (stored) {
      f = std::move(stored->fragment);
      reached_end = stored->reached_end;
      r.reused.fragments.push_back(id);
    } else {
      const std::span<const ScanFrame> all = cursor.fill(count + 1);  // one more: is this the last fragment?
      if (all.empty()) break;
      f = make_fragment(id, all.first(std::min(count, all.size())), source.camera(), o);
      reached_end = cursor.source_ended() && cursor.window_size() <= count &&
                    f.stats.frames_offered == cursor.window_size();
      if (!f.frames.empty()) write_fragment(outdir, f, reached_end, d);
    }
    if (cb) cb("fragments", cursor.frames_read(), source.frame_count());
    begin = f.next_ordinal;
    if (!f.frames.empty()) {
      digests.push_back(d);
      // Its cloud is on disk (fragment_%03d.ply); stages 2 and 4 load it
      // when they need it, so memory does not grow with the fragments.
      f.cloud = PointCloud{};
      r.fragments.push_back(std::move(f));
      ++id;
    }
    if (reached_end) break;
  }
  remove_fragments_from(outdir, static_cast<int>(r.fragments.size()));
  // Frames read: the rest of the scan is read in stage 5 anyway.
  r.frames_read = cursor.frames_read();
  r.frames_unreadable = cursor.frames_unreadable();
  return digests;
}

std::vector<Pose> chained_poses(const std::vector<Fragment>& fragments) {
  std::vector<Pose> w;
  for (std::size_t s = 0; s < fragments.size(); ++s)
    w.push_back(s == 0 ? Pose::Identity() : Pose(w.back() * fragments[s - 1].graph.nodes.back()));
  return w;
}

std::vector<PosedFrame> posed_frames(const std::vector<Fragment>& fragments, const std::vector<Pose>& w,
                                     const std::vector<bool>& placed) {
  std::vector<PosedFrame> out;
  for (std::size_t s = 0; s < fragments.size(); ++s) {
    if (!placed[s]) continue;
    const Fragment& f = fragments[s];
    for (std::size_t k = 0; k < f.frames.size(); ++k) {
      const FragmentFrame& x = f.frames[k];
      if (!out.empty() && x.ordinal <= out.back().ordinal) continue;  // the shared border frame
      out.push_back({x.ordinal, {x.timestamp_s, x.index, w[s] * f.graph.nodes[k]}});
    }
  }
  return out;
}

std::size_t tracked_frames(const std::vector<Fragment>& fragments) {
  std::size_t n = 0, last = 0;
  for (const Fragment& f : fragments)
    for (const FragmentFrame& x : f.frames)
      if (n == 0 || x.ordinal > last) ++n, last = x.ordinal;
  return n;
}

HifiStatus hifi_status(const HifiResult& r) {
  for (bool p : r.placed)
    if (!p) return HifiStatus::kLost;
  for (const Fragment& f : r.fragments)
    if (f.lost) return HifiStatus::kPartial;
  return HifiStatus::kSuccess;
}

}  // namespace objscan::hifi::detail
