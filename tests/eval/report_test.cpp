#include "objscan/eval/report.h"

#include <string>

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
