#include "objscan/dataset/screen.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "objscan/core/error.h"
#include "objscan/dataset/util.h"
#include "objscan/io/frame_source.h"
#include "objscan/segment/mode.h"

namespace objscan::dataset {

namespace fs = std::filesystem;
using nlohmann::json;

void ScreenOptions::check() const {
  require(min_valid_depth >= 0 && min_valid_depth <= 1, "screen: min valid depth must be in [0, 1]");
  require(gap_factor > 1, "screen: the gap factor must be above 1");
  require(max_dropped_fraction >= 0 && max_bad_fraction >= 0 && max_fast_pairs >= 0,
          "screen: fractions must not be negative");
  require(fast_pair_moved > 0 && fast_pair_moved <= 1, "screen: the moved-pixel fraction must be in (0, 1]");
  require(motion_change_m > 0, "screen: the motion depth change must be positive");
  require(sample_step >= 1, "screen: the sample step must be at least 1");
  require(min_duration_s >= 0, "screen: the minimum duration must not be negative");
}

json ScreenOptions::to_json() const {
  return {{"min_frames", min_frames},       {"min_duration_s", min_duration_s},
          {"min_valid_depth", min_valid_depth}, {"gap_factor", gap_factor},
          {"max_dropped_fraction", max_dropped_fraction}, {"max_out_of_order", max_out_of_order},
          {"max_bad_fraction", max_bad_fraction}, {"motion_change_m", motion_change_m},
          {"fast_pair_moved", fast_pair_moved}, {"max_fast_pairs", max_fast_pairs},
          {"sample_step", sample_step},     {"check_duplicates", check_duplicates}};
}

json ScreenMeasures::to_json() const {
  return {{"frames", frames},
          {"bad_frames", bad_frames},
          {"has_timestamps", has_timestamps},
          {"duration_s", duration_s},
          {"median_interval_s", median_interval_s},
          {"mean_valid_depth", mean_valid_depth},
          {"missing_numbers", missing_numbers},
          {"time_gap_drops", time_gap_drops},
          {"out_of_order", out_of_order},
          {"pairs", pairs},
          {"fast_pairs", fast_pairs},
          {"width", width},
          {"height", height},
          {"mode", mode},
          {"mode_static_share", mode_static_share}};
}

std::string reason_kind(const std::string& reason) { return reason.substr(0, reason.find(':')); }

namespace {

// Per-frame state carried from one frame to the next.
struct Scanner {
  Scanner(const ScreenOptions& options, ScreenMeasures& measures) : o(options), m(measures) {}
  const ScreenOptions& o;
  ScreenMeasures& m;
  std::vector<float> prev, cur;  // sampled depth
  std::vector<double> intervals;
  double valid_sum = 0.0;
  bool have_prev = false;
  std::int64_t last_index = 0;
  double last_time = 0.0;
  std::size_t seen = 0;  // frames visited (ok or bad)

  void order(std::int64_t index, double t) {
    if (seen > 0) {
      if (index > last_index + 1) m.missing_numbers += static_cast<std::size_t>(index - last_index - 1);
      if (m.has_timestamps) {
        if (!(t > last_time)) ++m.out_of_order;
        else intervals.push_back(t - last_time);
      }
    }
    last_index = index;
    last_time = t;
    ++seen;
  }

  void motion(const ImageF& depth) {
    cur.clear();
    for (int y = 0; y < depth.height(); y += o.sample_step)
      for (int x = 0; x < depth.width(); x += o.sample_step) cur.push_back(depth(x, y));
    if (have_prev && prev.size() == cur.size()) {
      std::size_t both = 0, moved = 0;
      for (std::size_t i = 0; i < cur.size(); ++i) {
        if (!(cur[i] > 0) || !(prev[i] > 0)) continue;
        ++both;
        if (std::abs(cur[i] - prev[i]) > o.motion_change_m) ++moved;
      }
      ++m.pairs;
      if (both > 0 && static_cast<double>(moved) > o.fast_pair_moved * static_cast<double>(both)) ++m.fast_pairs;
    }
    std::swap(prev, cur);
    have_prev = true;
  }

  void frame(const RgbdFrame& f) {
    valid_sum += valid_depth_fraction(f.depth_m);
    motion(f.depth_m);
    ++m.frames;
  }

  void finish() {
    if (m.frames > 0) m.mean_valid_depth = valid_sum / static_cast<double>(m.frames);
    if (intervals.empty()) return;
    std::vector<double> sorted = intervals;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    m.median_interval_s = sorted[sorted.size() / 2];
    for (double dt : intervals)
      if (dt > o.gap_factor * m.median_interval_s)
        m.time_gap_drops += static_cast<std::size_t>(std::lround(dt / m.median_interval_s)) - 1;
  }
};

void measure(io::FrameSource& source, const ScreenOptions& o, ScreenMeasures& m) {
  m.has_timestamps = source.has_timestamps();
  m.width = source.camera().width;
  m.height = source.camera().height;
  Scanner s(o, m);
  RgbdFrame f;
  double first_time = 0.0;
  for (io::FrameStatus st; (st = source.next(f)) != io::FrameStatus::kEnd;) {
    if (s.seen == 0) first_time = f.timestamp_s;
    s.order(f.index, f.timestamp_s);
    if (st == io::FrameStatus::kOk) s.frame(f);
    else {
      ++m.bad_frames;
      s.have_prev = false;
    }
  }
  s.finish();
  if (m.has_timestamps && s.seen > 0) m.duration_s = s.last_time - first_time;
}

// Opens a scan as the pipeline would; if only its intrinsics are missing
// (a non-640x480 scan without its sidecar), opens it with a neutral camera:
// screening measures images, not geometry.
std::unique_ptr<io::FrameSource> open_for_screening(const fs::path& path) {
  io::SourceOptions so;
  so.compute_intensity = false;
  so.load_ground_truth = false;
  try {
    return io::open_frame_source(path, so);
  } catch (const FormatError& e) {
    if (std::string(e.what()).find("intrinsics") == std::string::npos) throw;
    so.camera = PinholeCamera{1.0, 1.0, 0.5, 0.5, 1, 1};
    try {
      return io::open_frame_source(path, so);
    } catch (const Error&) {
      throw e;
    }
  }
}

std::vector<std::string> judge(const ScreenMeasures& m, const ScreenOptions& o) {
  std::vector<std::string> r;
  const std::size_t total = m.frames + m.bad_frames;
  if (m.frames < o.min_frames) r.push_back(fmt::format("too short: {} frames (< {})", m.frames, o.min_frames));
  else if (m.has_timestamps && m.duration_s < o.min_duration_s)
    r.push_back(fmt::format("too short: {:.2f} s (< {} s)", m.duration_s, o.min_duration_s));
  if (m.frames > 0 && m.mean_valid_depth < o.min_valid_depth)
    r.push_back(fmt::format("too little valid depth: {:.1f}% of pixels (< {:.1f}%)", 100 * m.mean_valid_depth,
                            100 * o.min_valid_depth));
  if (total > 0 && static_cast<double>(m.dropped()) > o.max_dropped_fraction * static_cast<double>(total + m.dropped()))
    r.push_back(fmt::format("dropped frames: {} ({} numbers missing, {} implied by timestamp gaps)",
                            m.dropped(), m.missing_numbers, m.time_gap_drops));
  if (m.out_of_order > o.max_out_of_order)
    r.push_back(fmt::format("out-of-order frames: {} timestamps not after the previous one", m.out_of_order));
  if (total > 0 && static_cast<double>(m.bad_frames) > o.max_bad_fraction * static_cast<double>(total))
    r.push_back(fmt::format("unreadable frames: {} of {}", m.bad_frames, total));
  if (m.pairs > 0 && static_cast<double>(m.fast_pairs) > o.max_fast_pairs * static_cast<double>(m.pairs))
    r.push_back(fmt::format("too fast motion: {} of {} frame pairs change depth at over {:.0f}% of pixels",
                            m.fast_pairs, m.pairs, 100 * o.fast_pair_moved));
  return r;
}

}  // namespace

ScreenRecord screen_scan(const fs::path& path, const ScreenOptions& o, ScreenMeasures* out) {
  o.check();
  ScreenMeasures m;
  ScreenRecord rec;
  rec.options_json = o.to_json().dump();
  try {
    const auto source = open_for_screening(path);
    measure(*source, o, m);
    const segment::ModeEvidence mode = segment::detect_mode(*source);
    m.mode = mode.decided ? segment::to_string(mode.mode) : "";
    m.mode_static_share = mode.least_static_share;
    rec.reasons = judge(m, o);
  } catch (const Error& e) {
    rec.reasons = {fmt::format("unreadable: {}", e.what())};
  }
  rec.passed = rec.reasons.empty();
  rec.measures_json = m.to_json().dump();
  rec.screened = utc_now();
  if (out) *out = m;
  return rec;
}

namespace {

// Updates the scan's facts from what screening measured.
void store_facts(Catalog& c, ScanRecord s, const ScreenRecord& r, const std::string& hash) {
  const json m = json::parse(r.measures_json);
  if (m.value("frames", 0) > 0) {
    s.frames = m.value("frames", std::int64_t{0});
    if (m.value("has_timestamps", false)) s.duration_s = m.value("duration_s", 0.0);
    s.width = m.value("width", 0);
    s.height = m.value("height", 0);
  }
  if (!hash.empty()) s.content_hash = hash;
  if (s.mode == ScanMode::unknown && !m.value("mode", std::string()).empty())
    s.mode = parse_mode(m.value("mode", std::string()));  // the detector's; a mode given by hand stays
  std::error_code ec;
  if (s.path && fs::exists(*s.path, ec)) s.size_bytes = static_cast<std::int64_t>(disk_size(*s.path));
  c.put_scan(s);
}

void flag_duplicates(Catalog& c) {
  std::map<std::string, std::string> first_of;  // hash -> smallest id
  {
    sql::Stmt st(c.db(), "SELECT id, content_hash FROM scans WHERE content_hash IS NOT NULL ORDER BY id");
    while (st.step()) first_of.emplace(st.text(1), st.text(0));
  }
  std::vector<ScreenRecord> changed;
  auto screened = c.screening();
  for (auto& [id, rec] : screened) {
    const auto s = c.find_scan(id);
    std::vector<std::string> reasons;
    for (auto& r : rec.reasons)
      if (reason_kind(r) != "duplicate") reasons.push_back(r);
    if (s && s->content_hash) {
      const auto it = first_of.find(*s->content_hash);
      if (it != first_of.end() && it->second != id)
        reasons.push_back(fmt::format("duplicate: same content as {}", it->second));
    }
    if (reasons != rec.reasons) {
      rec.reasons = reasons;
      rec.passed = reasons.empty();
      changed.push_back(rec);
    }
  }
  c.record_screening(changed);
}

void count(Catalog& c, const std::vector<ScanRecord>& scans, ScreenSummary& sum) {
  const auto screened = c.screening();
  for (const auto& s : scans) {
    const auto it = screened.find(s.id);
    if (it == screened.end()) continue;
    if (it->second.passed) ++sum.passed;
    else ++sum.flagged;
    for (const auto& r : it->second.reasons) ++sum.flags[reason_kind(r)];
  }
}

}  // namespace

ScreenSummary screen_catalog(Catalog& catalog, const ScanFilter& filter, const ScreenOptions& o,
                             int jobs, bool force, const std::atomic<bool>* cancel,
                             const std::function<void(const ScreenRecord&)>& on_done) {
  o.check();
  require(jobs >= 1, "screen: jobs must be at least 1");
  ScanFilter f = filter;
  f.local_only = true;
  const auto scans = catalog.scans(f);
  for (const auto& s : scans)
    if (!fs::exists(*s.path))
      throw_for_file<IoError>(*s.path, "the data of scan {} vanished", s.id);
  const std::string opts = o.to_json().dump();
  const auto before = catalog.screening();
  std::vector<const ScanRecord*> todo;
  ScreenSummary sum;
  for (const auto& s : scans) {
    const auto it = before.find(s.id);
    if (!force && it != before.end() && it->second.options_json == opts) ++sum.skipped;
    else todo.push_back(&s);
  }
  std::atomic<std::size_t> next{0};
  std::mutex mu;
  std::exception_ptr error;
  std::atomic<bool> failed{false};
  auto work = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < todo.size();) {
      if ((cancel && cancel->load()) || failed.load()) break;
      try {
        const ScanRecord& s = *todo[i];
        ScreenRecord r = screen_scan(*s.path, o);
        r.scan_id = s.id;
        const std::string hash = o.check_duplicates ? content_hash(*s.path) : std::string();
        std::lock_guard g(mu);
        store_facts(catalog, s, r, hash);
        catalog.record_screening(std::span<const ScreenRecord>(&r, 1));
        ++sum.screened;
        if (on_done) on_done(r);
      } catch (...) {
        std::lock_guard g(mu);
        if (!error) error = std::current_exception();
        failed = true;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::min<int>(jobs, static_cast<int>(todo.size())); ++t) pool.emplace_back(work);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  if (o.check_duplicates) flag_duplicates(catalog);
  count(catalog, scans, sum);
  return sum;
}

}  // namespace objscan::dataset
