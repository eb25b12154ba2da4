#include "objscan/inspect/tracker_signals.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "objscan/core/error.h"

namespace objscan::inspect {

namespace {

using nlohmann::json;

std::size_t count_of(const json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<std::size_t>() : 0;
}

// The p-th percentile (nearest rank) of v (0 if empty); v is reordered.
double percentile(std::vector<double>& v, double p) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(std::min<double>(double(v.size()) - 1.0, p / 100.0 * double(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

void read_frame_log(const std::filesystem::path& file, TrackerSignals& s) {
  std::ifstream in(file);
  if (!in) throw_for_file<IoError>(file.string(), "cannot open");
  std::string line;
  if (!std::getline(in, line)) throw_for_file(file.string(), "empty (no header)");
  std::map<std::string, std::size_t> col;
  const std::vector<std::string> header = split(line);
  for (std::size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  for (const char* name : {"accepted", "icp_usable", "icp_inliers", "icp_rmse_mm", "step_cm", "step_deg"})
    if (!col.count(name)) throw_for_file(file.string(), "no column '{}' in the header", name);
  std::vector<double> ratio, rmse;
  std::size_t row = 1;
  bool first = true;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty()) continue;
    const std::vector<std::string> cells = split(line);
    if (cells.size() != header.size())
      throw_for_file(file.string(), "line {}: {} fields, the header has {}", row, cells.size(), header.size());
    try {
      if (cells[col["accepted"]] != "1") continue;
      if (first) {  // the first accepted frame has no odometry
        first = false;
        continue;
      }
      const double usable = std::stod(cells[col["icp_usable"]]), inliers = std::stod(cells[col["icp_inliers"]]);
      if (usable > 0) ratio.push_back(inliers / usable);
      rmse.push_back(std::stod(cells[col["icp_rmse_mm"]]));
      s.max_step_cm = std::max(s.max_step_cm, std::stod(cells[col["step_cm"]]));
      s.max_step_deg = std::max(s.max_step_deg, std::stod(cells[col["step_deg"]]));
    } catch (const std::logic_error&) {
      throw_for_file(file.string(), "line {}: a field is not a number", row);
    }
  }
  s.has_frame_log = true;
  s.median_inlier_ratio = percentile(ratio, 50.0);
  s.low_inlier_ratio = percentile(ratio, 5.0);
  s.median_icp_rmse_mm = percentile(rmse, 50.0);
  s.high_icp_rmse_mm = percentile(rmse, 95.0);
}

}  // namespace

TrackerSignals read_tracker_signals(const json& report, const std::filesystem::path& frames_csv) {
  TrackerSignals s;
  s.pipeline = report.value("pipeline", "fast");
  s.status = report.value("status", "");
  if (const auto it = report.find("lost_at"); it != report.end() && it->is_number_integer())
    s.lost_at = it->get<std::int64_t>();
  if (const auto it = report.find("reason"); it != report.end() && it->is_string())
    s.lost_reason = it->get<std::string>();
  const json frames = report.value("frames", json::object());
  s.frames_read = count_of(frames, "read");
  s.frames_tracked = count_of(frames, "tracked");
  s.frames_rejected = count_of(frames, "rejected");
  s.rejected_share = s.frames_read ? double(s.frames_rejected) / double(s.frames_read) : 0.0;
  for (const json& g : report.value("gaps", json::array())) {
    s.gaps += g.value("resumed", false) ? 1 : 0;
    s.longest_gap_s = std::max(s.longest_gap_s, g.value("seconds", 0.0));
    s.relocalisations += g.value("relocalised", false) ? 1 : 0;
  }
  const json losses = report.value("tracking_losses", json::array());
  s.tracking_losses = losses.size();
  s.unplaced_fragments = report.value("unplaced", json::array()).size();
  if (s.pipeline == "hifi" && !s.lost_at)
    for (const json& l : losses)
      if (l.contains("frame") && l["frame"].is_number_integer()) {
        s.lost_at = l["frame"].get<std::int64_t>();
        s.lost_reason = l.value("reason", "");
        break;
      }
  std::error_code ec;
  if (std::filesystem::is_regular_file(frames_csv, ec)) read_frame_log(frames_csv, s);
  return s;
}

json to_json(const TrackerSignals& s) {
  json j = {{"pipeline", s.pipeline},
            {"status", s.status},
            {"lost_at", s.lost_at ? json(*s.lost_at) : json(nullptr)},
            {"lost_reason", s.lost_reason},
            {"frames_read", s.frames_read},
            {"frames_tracked", s.frames_tracked},
            {"frames_rejected", s.frames_rejected},
            {"rejected_share", s.rejected_share},
            {"gaps", s.gaps},
            {"longest_gap_s", s.longest_gap_s},
            {"relocalisations", s.relocalisations},
            {"tracking_losses", s.tracking_losses},
            {"unplaced_fragments", s.unplaced_fragments}};
  if (s.has_frame_log)
    j["frame_log"] = {{"median_inlier_ratio", s.median_inlier_ratio},
                      {"low_inlier_ratio", s.low_inlier_ratio},
                      {"median_icp_rmse_mm", s.median_icp_rmse_mm},
                      {"high_icp_rmse_mm", s.high_icp_rmse_mm},
                      {"max_step_cm", s.max_step_cm},
                      {"max_step_deg", s.max_step_deg}};
  return j;
}

}  // namespace objscan::inspect
