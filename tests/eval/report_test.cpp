#include "objscan/eval/report.h"

#include <algorithm>
#include <string>
#include <vector>

#include "eval_fixtures.h"
#include "objscan/eval/svg_plot.h"
#include "testing/testing.h"

namespace objscan::eval {
namespace {

using ::testing::HasSubstr;

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

TEST(Report, TrajectoryJsonTextAndSvg) {
  const Trajectory gt = testing::smooth_trajectory(200);
  Trajectory est = gt;
  for (std::size_t i = 0; i < est.size(); ++i) est[i].world_from_camera.translation().x() += 0.001 * (i % 7);
  const TrajectoryEvaluation e = evaluate_trajectory(gt, est);
  const nlohmann::json j = to_json(e);
  EXPECT_EQ(j["matched"], 200);
  EXPECT_EQ(j["association"]["method"], "timestamp");
  EXPECT_EQ(j["alignment"], "se3");
  EXPECT_DOUBLE_EQ(j["ate_m"]["rmse"].get<double>(), e.ate_m.rmse);
  EXPECT_EQ(j["rpe"]["pairs"], e.rpe.pairs);
  EXPECT_EQ(j["rpe"]["delta_unit"], "seconds");
  EXPECT_THAT(format_report(e), HasSubstr("ATE translation: rmse"));
  const std::string svg = trajectory_plot_svg(gt, est, e);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_THAT(svg, HasSubstr("</svg>\n"));
  EXPECT_EQ(count(svg, "<polyline"), 3u);  // gt, estimate, error over time
  EXPECT_EQ(count(svg, "<text"), count(svg, "</text>"));
  EXPECT_THAT(svg, HasSubstr("top view (x-z)"));  // the path extends least along y
  EXPECT_THAT(format_report(e), HasSubstr("matched frames: ground truth 0..199, estimate 0..199; 200 pairs"));
  EXPECT_EQ(j["matched_frames"]["same_index"], 200);
}

// The text of every <text> element, in order.
std::vector<std::string> texts(const std::string& svg) {
  std::vector<std::string> out;
  for (std::size_t p = svg.find("<text"); p != std::string::npos; p = svg.find("<text", p + 1)) {
    const std::size_t begin = svg.find('>', p) + 1;
    out.push_back(svg.substr(begin, svg.find("</text>", begin) - begin));
  }
  return out;
}

// True if no element of the SVG names an attribute twice (XML forbids it:
// a renderer refuses the whole file).
bool attributes_unique(const std::string& svg) {
  for (std::size_t p = svg.find('<'); p != std::string::npos; p = svg.find('<', p + 1)) {
    const std::string tag = svg.substr(p, svg.find('>', p) - p);
    std::vector<std::string> names;
    for (std::size_t eq = tag.find("=\""); eq != std::string::npos; eq = tag.find("=\"", eq + 1)) {
      const std::size_t begin = tag.rfind(' ', eq) + 1;
      names.push_back(tag.substr(begin, eq - begin));
      eq = tag.find('"', eq + 2);  // past the value
    }
    std::sort(names.begin(), names.end());
    if (std::adjacent_find(names.begin(), names.end()) != names.end()) return false;
  }
  return true;
}

bool has_text(const std::vector<std::string>& t, const std::string& what) {
  return std::find(t.begin(), t.end(), what) != t.end();
}

TEST(Report, PlotHasALegendTicksAndSecondsForTimedPoses) {
  const Trajectory gt = testing::smooth_trajectory(300);  // 10 s at 30 Hz, stamps from 1000 s
  Trajectory est = gt;
  for (std::size_t i = 0; i < est.size(); ++i) est[i].world_from_camera.translation().y() += 0.002 * (i % 5);
  const TrajectoryEvaluation e = evaluate_trajectory(gt, est);
  const std::string svg = trajectory_plot_svg(gt, est, e);
  const std::vector<std::string> t = texts(svg);
  EXPECT_TRUE(attributes_unique(svg));
  // The legend names every line's colour.
  EXPECT_EQ(count(svg, "class=\"legend\""), 2u);
  EXPECT_TRUE(has_text(t, "ground truth"));
  EXPECT_TRUE(has_text(t, "estimate (se3 aligned)"));
  EXPECT_TRUE(has_text(t, "error (estimate vs ground truth)"));
  EXPECT_TRUE(has_text(t, "RMSE"));
  // Time from the first matched pose in seconds: ticks 0 .. 10 s, with their values.
  EXPECT_TRUE(has_text(t, "time (s)"));
  EXPECT_FALSE(has_text(t, "frame"));
  EXPECT_TRUE(has_text(t, "0")) << svg;
  EXPECT_TRUE(has_text(t, "4"));
  EXPECT_TRUE(has_text(t, "8"));
  EXPECT_FALSE(has_text(t, "1000"));  // not the absolute stamps
  // Error axis in cm, the top view's in m: x = 1.5 cos(s), s = 0 .. 3: -1.5 .. 1.5.
  EXPECT_TRUE(has_text(t, "ATE (cm)"));
  EXPECT_TRUE(has_text(t, "x (m)"));
  EXPECT_TRUE(has_text(t, "z (m)"));
  EXPECT_TRUE(has_text(t, "-1.0"));
  EXPECT_TRUE(has_text(t, "1.0"));
  EXPECT_TRUE(has_text(t, "0.0"));
  EXPECT_GE(count(svg, "class=\"axes\""), 2u);
}

// Poses whose stamps are frame numbers (no capture times: .log, pose
// folders, 7-Scenes): the axis counts frames, the scan's own numbers.
TEST(Report, PlotCountsFramesWhenPosesHaveNoTime) {
  Trajectory gt = testing::smooth_trajectory(300);
  for (auto& p : gt) p.index += 500, p.timestamp_s = static_cast<double>(p.index);  // frames 500..799
  const Trajectory est = gt;
  const TrajectoryEvaluation e = evaluate_trajectory(gt, est);
  ASSERT_EQ(e.association_used, Association::kIndex);
  const std::vector<std::string> t = texts(trajectory_plot_svg(gt, est, e));
  EXPECT_TRUE(has_text(t, "frame"));
  EXPECT_FALSE(has_text(t, "time (s)"));
  EXPECT_TRUE(has_text(t, "500"));
  EXPECT_TRUE(has_text(t, "700"));
  for (const std::string& s : t) EXPECT_FALSE(s.ends_with(" s") || s.find("(s)") != std::string::npos) << s;
}

TEST(Report, MeshJsonAndText) {
  const std::vector<Eigen::Vector3f> a{{0, 0, 0}, {1, 0, 0}}, b{{0, 0, 0.002f}};
  MeshEvalOptions o;
  o.threshold_m = 0.005;
  const MeshEvaluation e = evaluate_points(a, b, o);
  const nlohmann::json j = to_json(e);
  EXPECT_EQ(j["est_points"], 2);
  EXPECT_DOUBLE_EQ(j["precision"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j["recall"].get<double>(), 1.0);
  EXPECT_THAT(format_report(e), HasSubstr("F-score 0.6667"));
}

}  // namespace
}  // namespace objscan::eval
