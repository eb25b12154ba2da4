#include "objscan/eval/svg_plot.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <limits>
#include <vector>

#include <fmt/format.h>

#include "objscan/core/atomic_file.h"

namespace objscan::eval {

namespace {

constexpr double kPanel = 460.0;                   // panel size, SVG units
constexpr double kLeft = 70.0;                     // left of the first panel: its tick labels and axis title
constexpr double kTop = 62.0;                      // above the panels: title and legend
constexpr double kGap = 90.0;                      // between the panels: the right one's tick labels and title
constexpr double kBottom = 50.0;                   // below the panels: tick labels and axis titles
constexpr double kRightX = kLeft + kPanel + kGap;  // left edge of the right panel
constexpr int kTickFont = 11;                      // font size of tick labels (other text: 13)
constexpr double kPad = 0.04;                      // share of a range left free at each end, so lines clear the frame

constexpr const char* kGtColour = "#222";
constexpr const char* kEstColour = "#e4572e";
constexpr const char* kErrorColour = "#1f77b4";
constexpr const char* kRmseColour = "#888";

struct Range {
  double lo = std::numeric_limits<double>::max();
  double hi = std::numeric_limits<double>::lowest();
  void add(double v) { lo = std::min(lo, v), hi = std::max(hi, v); }
  double size() const { return hi - lo; }
  // The range grown by kPad of its size at each end (a point's range by `min_half` about it).
  Range padded(double min_half) const {
    const double pad = std::max(size() * kPad, size() > 0 ? 0.0 : min_half);
    return {lo - pad, hi + pad};
  }
};

// Maps data coordinates to a panel at (left, top); y grows upwards.
struct Mapping {
  double left, top;
  Range x, y;  // the data ranges the panel shows
  double px(double v) const { return left + (v - x.lo) / x.size() * kPanel; }
  double py(double v) const { return top + kPanel - (v - y.lo) / y.size() * kPanel; }
};

// A mapping whose units are the same along x and y (a map must not stretch),
// the data centred along the axis it does not fill.
Mapping fit_equal(Range x, Range y, double left, double top) {
  const double side = std::max(x.size(), y.size());
  for (Range* r : {&x, &y}) {
    const double mid = 0.5 * (r->lo + r->hi);
    *r = {mid - 0.5 * side, mid + 0.5 * side};
  }
  return {left, top, x, y};
}

// Tick values of a range at the finest 1-2-5 step that gives at most
// target + 2 ticks, and the decimals that step needs.
struct Ticks {
  std::vector<double> values;
  int decimals = 0;
};

Ticks nice_ticks(const Range& r, int target = 6) {
  Ticks t;
  const double raw = r.size() / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * magnitude;
    if (r.size() / step <= target + 2) break;
  }
  t.decimals = std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
  for (double v = std::ceil(r.lo / step - 1e-9) * step; v <= r.hi + 1e-9 * step; v += step)
    t.values.push_back(std::abs(v) < 1e-9 * step ? 0.0 : v);  // no "-0.00"
  return t;
}

// A polyline, skipping points closer than half a unit to the last one kept.
std::string polyline(const std::vector<std::array<double, 2>>& pts, std::string_view style) {
  std::string s = fmt::format("<polyline fill=\"none\" {} points=\"", style);
  std::array<double, 2> last{-1e30, -1e30};
  for (const auto& p : pts) {
    if (std::hypot(p[0] - last[0], p[1] - last[1]) < 0.5) continue;
    fmt::format_to(std::back_inserter(s), "{:.1f},{:.1f} ", p[0], p[1]);
    last = p;
  }
  return s + "\"/>\n";
}

std::string text(double x, double y, std::string_view body, std::string_view extra = "", int font_size = 13) {
  return fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-family=\"sans-serif\" font-size=\"{}\" {}>{}</text>\n",
                     x, y, font_size, extra, body);
}

std::string line(double x1, double y1, double x2, double y2, std::string_view style) {
  return fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" {}/>\n", x1, y1, x2, y2, style);
}

std::string frame(double left, double top) {
  return fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#999\"/>\n", left,
                     top, kPanel, kPanel);
}

// Grid lines, tick marks and labels of both axes, and their titles.
std::string axes(const Mapping& m, std::string_view x_title, std::string_view y_title) {
  std::string s = "<g class=\"axes\">\n";
  const Ticks tx = nice_ticks(m.x), ty = nice_ticks(m.y);
  const double bottom = m.top + kPanel, right = m.left + kPanel;
  for (const double v : tx.values) {
    const double x = m.px(v);
    s += line(x, m.top, x, bottom, "stroke=\"#eee\"");
    s += line(x, bottom, x, bottom + 5, "stroke=\"#999\"");
    s += text(x, bottom + 18, fmt::format("{:.{}f}", v, tx.decimals), "text-anchor=\"middle\"", kTickFont);
  }
  for (const double v : ty.values) {
    const double y = m.py(v);
    s += line(m.left, y, right, y, "stroke=\"#eee\"");
    s += line(m.left - 5, y, m.left, y, "stroke=\"#999\"");
    s += text(m.left - 8, y + 4, fmt::format("{:.{}f}", v, ty.decimals), "text-anchor=\"end\"", kTickFont);
  }
  s += text(m.left + kPanel / 2, bottom + 38, x_title, "text-anchor=\"middle\"");
  const double ty_x = m.left - 52, ty_y = m.top + kPanel / 2;
  s += text(ty_x, ty_y, y_title, fmt::format("text-anchor=\"middle\" transform=\"rotate(-90 {:.1f} {:.1f})\"", ty_x, ty_y));
  return s + "</g>\n";
}

// One legend entry: a short stroke in the line's style, then its name; returns the x after it.
double legend_entry(std::string& s, double x, double y, std::string_view style, std::string_view name) {
  s += line(x, y - 4, x + 22, y - 4, style);
  s += text(x + 28, y, name);
  return x + 28 + 7.2 * static_cast<double>(name.size()) + 18;  // about 7 units per character at 13 px
}

std::string legend(double x, double y, const std::vector<std::pair<std::string, std::string>>& entries) {
  std::string s = "<g class=\"legend\">\n";
  for (const auto& [style, name] : entries) x = legend_entry(s, x, y, style, name);
  return s + "</g>\n";
}

std::string stroke(const char* colour, double width, std::string_view extra = "") {
  return fmt::format("stroke=\"{}\" stroke-width=\"{}\"{}{}", colour, width, extra.empty() ? "" : " ", extra);
}

// The two axes along which the points extend most, in axis order.
std::array<int, 2> top_view_axes(const std::vector<Eigen::Vector3d>& p) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::max()), hi = -lo;
  for (const auto& q : p) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  int drop = 0;
  (hi - lo).minCoeff(&drop);
  if (drop == 0) return {1, 2};
  if (drop == 1) return {0, 2};
  return {0, 1};
}

std::string top_view(const Trajectory& gt, const Trajectory& est, const TrajectoryEvaluation& e) {
  std::vector<Eigen::Vector3d> g, a;
  for (const auto& p : gt) g.push_back(p.world_from_camera.translation());
  for (const auto& p : est) a.push_back(e.gt_from_est * p.world_from_camera.translation());
  const auto [u, v] = top_view_axes(g);
  Range ru, rv;
  for (const auto* set : {&g, &a})
    for (const auto& q : *set) ru.add(q[u]), rv.add(q[v]);
  const Mapping m = fit_equal(ru.padded(0.05), rv.padded(0.05), kLeft, kTop);
  std::vector<std::array<double, 2>> gp, ap;
  for (const auto& q : g) gp.push_back({m.px(q[u]), m.py(q[v])});
  for (const auto& q : a) ap.push_back({m.px(q[u]), m.py(q[v])});
  const char* names = "xyz";
  std::string s = axes(m, fmt::format("{} (m)", names[u]), fmt::format("{} (m)", names[v]));
  s += frame(kLeft, kTop);
  s += polyline(gp, stroke(kGtColour, 1.5));
  s += polyline(ap, stroke(kEstColour, 1.2));
  s += text(kLeft, kTop - 34, fmt::format("top view ({}-{}), metres", names[u], names[v]), "font-weight=\"bold\"");
  s += legend(kLeft, kTop - 12,
              {{stroke(kGtColour, 1.5), "ground truth"},
               {stroke(kEstColour, 1.2), fmt::format("estimate ({} aligned)", to_string(e.options.alignment))}});
  return s;
}

// The x of the error plot: seconds from the first matched pose where the
// poses carry capture times, else frame numbers (a stamp that is a frame
// number is not a time).
struct TimeAxis {
  std::vector<double> x;  // per pair
  std::string title;
};

TimeAxis time_axis(const Trajectory& gt, const Trajectory& est, const TrajectoryEvaluation& e) {
  TimeAxis t;
  const bool gt_time = has_time(gt), est_time = !gt_time && has_time(est);
  if (gt_time || est_time) {
    const auto stamp = [&](const PosePair& p) { return gt_time ? gt[p.gt].timestamp_s : est[p.est].timestamp_s; };
    const double t0 = stamp(e.pairs.front());
    for (const PosePair& p : e.pairs) t.x.push_back(stamp(p) - t0);
    t.title = "time (s)";
  } else {
    for (const PosePair& p : e.pairs) t.x.push_back(static_cast<double>(gt[p.gt].index));
    t.title = "frame";
  }
  return t;
}

std::string error_over_time(const Trajectory& gt, const Trajectory& est, const TrajectoryEvaluation& e) {
  const TimeAxis time = time_axis(gt, est, e);
  Range rx, ry;
  ry.add(0.0);
  for (std::size_t k = 0; k < e.pairs.size(); ++k) rx.add(time.x[k]), ry.add(e.ate_errors_m[k] * 100.0);
  Range y = ry.padded(0.5);
  y.lo = 0.0;  // errors start at zero
  const Mapping m{kRightX, kTop, rx.padded(0.5), y};
  std::vector<std::array<double, 2>> data;
  for (std::size_t k = 0; k < e.pairs.size(); ++k) data.push_back({m.px(time.x[k]), m.py(e.ate_errors_m[k] * 100.0)});
  std::string s = axes(m, time.title, "ATE (cm)");
  s += frame(kRightX, kTop);
  s += polyline(data, stroke(kErrorColour, 1.2));
  const double y_rmse = m.py(e.ate_m.rmse * 100.0);
  s += line(kRightX, y_rmse, kRightX + kPanel, y_rmse, stroke(kRmseColour, 1.0, "stroke-dasharray=\"4 3\""));
  s += text(kRightX, kTop - 34,
            fmt::format("ATE per matched pose: RMSE {:.2f} cm, max {:.2f} cm", e.ate_m.rmse * 100.0,
                        e.ate_m.max * 100.0),
            "font-weight=\"bold\"");
  s += legend(kRightX, kTop - 12,
              {{stroke(kErrorColour, 1.2), "error (estimate vs ground truth)"},
               {stroke(kRmseColour, 1.0, "stroke-dasharray=\"4 3\""), "RMSE"}});
  return s;
}

}  // namespace

std::string trajectory_plot_svg(const Trajectory& gt, const Trajectory& est, const TrajectoryEvaluation& e) {
  const double width = kRightX + kPanel + 20, height = kTop + kPanel + kBottom;
  std::string s = fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\">\n"
      "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      width, height);
  if (!gt.empty() && !e.pairs.empty()) {
    s += top_view(gt, est, e);
    s += error_over_time(gt, est, e);
  }
  return s + "</svg>\n";
}

void write_trajectory_plot(const std::filesystem::path& path, const Trajectory& gt, const Trajectory& est,
                           const TrajectoryEvaluation& e) {
  write_file_atomic(path, trajectory_plot_svg(gt, est, e));
}

}  // namespace objscan::eval
