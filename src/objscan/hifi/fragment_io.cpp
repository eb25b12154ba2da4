#include "objscan/hifi/fragment_io.h"

#include <fmt/format.h>

#include "objscan/core/atomic_file.h"
#include "objscan/core/error.h"
#include "objscan/io/ply.h"
#include "objscan/posegraph/pose_graph_io.h"

namespace objscan::hifi {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json stats_json(const FragmentStats& s) {
  return {{"frames_offered", s.frames_offered},   {"frames_rejected", s.frames_rejected},
          {"keyframes", s.keyframes},             {"loop_closures_tried", s.loop_closures_tried},
          {"loop_closures_found", s.loop_closures_found}, {"loop_closures_pruned", s.loop_closures_pruned},
          {"cloud_points", s.cloud_points},       {"track_s", s.track_s},
          {"loop_s", s.loop_s},                   {"optimise_s", s.optimise_s},
          {"integrate_s", s.integrate_s}};
}

FragmentStats stats_from_json(const json& j) {
  FragmentStats s;
  s.frames_offered = j.at("frames_offered").get<std::size_t>();
  s.frames_rejected = j.at("frames_rejected").get<std::size_t>();
  s.keyframes = j.at("keyframes").get<std::size_t>();
  s.loop_closures_tried = j.at("loop_closures_tried").get<std::size_t>();
  s.loop_closures_found = j.at("loop_closures_found").get<std::size_t>();
  s.loop_closures_pruned = j.at("loop_closures_pruned").get<std::size_t>();
  s.cloud_points = j.at("cloud_points").get<std::size_t>();
  s.track_s = j.at("track_s").get<double>();
  s.loop_s = j.at("loop_s").get<double>();
  s.optimise_s = j.at("optimise_s").get<double>();
  s.integrate_s = j.at("integrate_s").get<double>();
  return s;
}

json loss_json(const std::optional<tracking::LossInfo>& l) {
  if (!l) return nullptr;
  return {{"frame", l->frame_index}, {"reason", tracking::to_string(l->reason)},
          {"reason_code", static_cast<int>(l->reason)}, {"detail", l->detail}};
}

std::optional<tracking::LossInfo> loss_from_json(const json& j) {
  if (j.is_null()) return std::nullopt;
  return tracking::LossInfo{j.at("frame").get<std::int64_t>(),
                            static_cast<tracking::LossReason>(j.at("reason_code").get<int>()),
                            j.at("detail").get<std::string>()};
}

json gaps_json(const std::vector<tracking::Gap>& gaps) {
  json out = json::array();
  for (const tracking::Gap& g : gaps)
    out.push_back({{"first", g.first_index}, {"last", g.last_index}, {"frames", g.frames}, {"seconds", g.seconds},
                   {"reason", tracking::to_string(g.reason)}, {"reason_code", static_cast<int>(g.reason)},
                   {"detail", g.detail}, {"relocalised", g.relocalised}});
  return out;
}

std::vector<tracking::Gap> gaps_from_json(const json& j) {
  std::vector<tracking::Gap> out;
  for (const json& g : j)
    out.push_back({g.at("first").get<std::int64_t>(), g.at("last").get<std::int64_t>(), g.at("frames").get<std::size_t>(),
                   g.at("seconds").get<double>(), static_cast<tracking::LossReason>(g.at("reason_code").get<int>()),
                   g.at("detail").get<std::string>(), g.at("relocalised").get<bool>()});
  return out;
}

}  // namespace

fs::path fragment_file(const fs::path& outdir, int id, const char* suffix) {
  return outdir / "fragments" / fmt::format("fragment_{:03d}{}", id, suffix);
}

json fragment_json(const Fragment& f) {
  json j = {{"id", f.id}, {"frames", f.frames.size()}, {"lost", f.lost}, {"loss", loss_json(f.loss)},
            {"gaps", gaps_json(f.gaps)}, {"next_ordinal", f.next_ordinal}, {"stats", stats_json(f.stats)}};
  if (!f.frames.empty()) {
    j["first_frame"] = f.frames.front().index;
    j["last_frame"] = f.frames.back().index;
  }
  return j;
}

void write_fragment(const fs::path& outdir, const Fragment& f, bool reached_end, const std::string& digest) {
  fs::create_directories(outdir / "fragments");
  io::write_ply(fragment_file(outdir, f.id, ".ply"), f.cloud);
  posegraph::write_pose_graph(fragment_file(outdir, f.id, ".json"), f.graph);
  json frames = json::array();
  for (const FragmentFrame& x : f.frames) frames.push_back({x.ordinal, x.index, x.timestamp_s});
  json meta = fragment_json(f);
  meta["digest"] = digest;
  meta["reached_end"] = reached_end;
  meta["frame_list"] = frames;  // [ordinal, index, timestamp_s] per node
  write_file_atomic(fragment_file(outdir, f.id, ".meta.json"), meta.dump(1) + "\n");
}

std::optional<StoredFragment> read_fragment(const fs::path& outdir, int id, const std::string& digest) {
  const fs::path meta_path = fragment_file(outdir, id, ".meta.json");
  std::error_code ec;
  if (!fs::exists(meta_path, ec)) return std::nullopt;
  try {
    const json meta = json::parse(read_file(meta_path));
    if (meta.at("digest") != digest) return std::nullopt;
    StoredFragment s;
    Fragment& f = s.fragment;
    f.id = id;
    f.lost = meta.at("lost").get<bool>();
    f.loss = loss_from_json(meta.at("loss"));
    f.gaps = gaps_from_json(meta.at("gaps"));
    f.next_ordinal = meta.at("next_ordinal").get<std::size_t>();
    f.stats = stats_from_json(meta.at("stats"));
    for (const json& x : meta.at("frame_list"))
      f.frames.push_back({x.at(0).get<std::size_t>(), x.at(1).get<std::int64_t>(), x.at(2).get<double>()});
    s.reached_end = meta.at("reached_end").get<bool>();
    f.graph = posegraph::read_pose_graph(fragment_file(outdir, id, ".json"));
    f.cloud = io::read_ply_point_cloud(fragment_file(outdir, id, ".ply"));
    if (f.graph.nodes.size() != f.frames.size() || f.frames.empty()) return std::nullopt;
    return s;
  } catch (const Error&) {
    return std::nullopt;  // unreadable or partial: made again
  } catch (const json::exception&) {
    return std::nullopt;
  }
}

void remove_fragments_from(const fs::path& outdir, int id) {
  for (;; ++id) {
    std::error_code ec;
    const bool any = fs::remove(fragment_file(outdir, id, ".meta.json"), ec);
    fs::remove(fragment_file(outdir, id, ".json"), ec);
    const bool ply = fs::remove(fragment_file(outdir, id, ".ply"), ec);
    if (!any && !ply) break;
  }
}

}  // namespace objscan::hifi
