#include "objscan/dataset/report.h"

#include <nlohmann/json.hpp>

#include "objscan/core/error.h"
#include "testing/testing.h"

namespace objscan::dataset {
namespace {

struct ReportFixture {
  std::optional<Catalog> c;
  RunRecord run;
  ReportFixture() {
    c.emplace(Catalog::create(objscan::testing::make_temp_dir("report")));
    for (const char* cat : {"car", "chair", "a|b"}) c->add_category(cat);
    RunRecord r;
    r.name = "fast";
    r.pipeline = "fast";
    r.job_command = "x";
    r.output_dir = "/tmp/fast";
    run = c->open_run(r);
    add("1", "car", Status::success);
    add("2", "car", Status::success);
    add("3", "car", Status::lost, "tracking lost");
    add("4", "car", Status::failed, "exit code 1: bad zip\nmore detail");
    add("5", "chair", Status::lost, "tracking lost");
    add("6", "chair", Status::success);
    add("7", nullptr, Status::rejected, "too short: 3 frames (< 100)");
    add("8", "a|b", Status::success);
  }
  void add(const char* id, const char* cat, Status st, const std::string& reason = {}) {
    ScanRecord s;
    s.id = id;
    if (cat) s.category = cat;
    // Scans 1-3 stationary, 6 handheld, the rest unknown.
    if (std::string(id) <= "3") s.mode = ScanMode::stationary;
    if (std::string(id) == "6") s.mode = ScanMode::handheld;
    c->put_scan(s);
    ResultRecord r;
    r.run_id = run.id;
    r.scan_id = id;
    r.status = st;
    r.reason = reason;
    c->record_result(r);
  }
};

TEST(DatasetReport, TableOnePerCategoryWithTotalsAndReasons) {
  ReportFixture f;
  const auto r = make_report(*f.c, "");  // the latest run
  ASSERT_EQ(r.rows.size(), 4u);
  EXPECT_EQ(r.rows[0].category, "car");
  EXPECT_EQ(r.rows[0].sequences, 4);
  EXPECT_EQ(r.rows[0].reconstructed, 2);
  EXPECT_DOUBLE_EQ(r.rows[0].success_rate(), 0.5);
  EXPECT_EQ(r.rows[1].category, "chair");
  EXPECT_EQ(r.total.sequences, 8);
  EXPECT_EQ(r.total.reconstructed, 4);
  EXPECT_EQ(r.total.lost, 2);
  EXPECT_EQ(r.total.failed, 1);
  EXPECT_EQ(r.total.rejected, 1);
  ASSERT_FALSE(r.failures.empty());
  EXPECT_EQ(r.failures[0].reason, "tracking lost");
  EXPECT_EQ(r.failures[0].count, 2);
  bool first_line_only = false;
  for (const auto& fr : r.failures) first_line_only |= fr.reason == "exit code 1: bad zip";
  EXPECT_TRUE(first_line_only);

  const std::string md = format_report(r, ReportFormat::md);
  EXPECT_THAT(md, ::testing::HasSubstr("| car | 4 | 2 | 50.0% | 1 | 1 | 0 |"));
  EXPECT_THAT(md, ::testing::HasSubstr("| **total** | 8 | 4 | 50.0% |"));
  EXPECT_THAT(md, ::testing::HasSubstr("a\\|b"));
  const std::string csv = format_report(r, ReportFormat::csv);
  EXPECT_THAT(csv, ::testing::HasSubstr("car,4,2,0.5000,1,1,0,0,0,0.0000\n"));
  EXPECT_THAT(csv, ::testing::HasSubstr("total,8,4,0.5000,2,1,1,0,0,0.0000\n"));
  const auto j = nlohmann::json::parse(format_report(r, ReportFormat::json));
  EXPECT_EQ(j["total"]["reconstructed"], 4);
  EXPECT_EQ(j["categories"].size(), 4u);
  const std::string html = format_report(r, ReportFormat::html);
  EXPECT_THAT(html, ::testing::HasSubstr("<td>car</td><td>4</td><td>2</td><td>50.0%</td>"));
  // The same counts by mode.
  ASSERT_EQ(r.modes.size(), 3u);
  EXPECT_EQ(r.modes[0].category, "stationary");
  EXPECT_EQ(r.modes[0].sequences, 3);
  EXPECT_EQ(r.modes[0].reconstructed, 2);
  EXPECT_EQ(r.modes[1].category, "handheld");
  EXPECT_EQ(r.modes[1].reconstructed, 1);
  EXPECT_EQ(r.modes[2].category, "unknown");
  EXPECT_EQ(r.modes[2].sequences, 4);
  EXPECT_THAT(md, ::testing::HasSubstr("| stationary | 3 | 2 | 66.7% | 1 | 0 | 0 |"));
  EXPECT_THAT(md, ::testing::HasSubstr("| handheld | 1 | 1 | 100.0% |"));
  EXPECT_EQ(j["modes"][1]["mode"], "handheld");
  EXPECT_THAT(html, ::testing::HasSubstr("<td>handheld</td><td>1</td><td>1</td><td>100.0%</td>"));
  EXPECT_THROW(parse_report_format("pdf"), InvalidArgument);
  EXPECT_THROW(make_report(*f.c, "nope"), InvalidArgument);
}

}  // namespace
}  // namespace objscan::dataset
