// The site generator on a small catalog built in the test: pages, links,
// thumbnails, meshes for the viewer, and the folder replaced atomically.
// (site_browser_test.sh loads such a site in headless Chromium.)
#include "objscan/site/site.h"

#include <fstream>
#include <regex>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "objscan/core/atomic_file.h"
#include "objscan/core/error.h"
#include "objscan/dataset/util.h"
#include "objscan/io/image_codec.h"
#include "objscan/io/ply.h"
#include "objscan/site/html.h"
#include "testing/testing.h"

namespace objscan::site {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// A closed box of 2 x 12 triangles per face ... simply a fine grid sphere.
TriangleMesh sphere(int n) {
  TriangleMesh m;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j < 2 * n; ++j) {
      const double th = 3.14159265 * i / n, ph = 3.14159265 * j / n;
      const Eigen::Vector3f p(float(std::sin(th) * std::cos(ph)), float(std::sin(th) * std::sin(ph)),
                              float(std::cos(th)));
      m.vertices.push_back(0.2f * p + Eigen::Vector3f(0, 0, 1));
      m.colors.push_back({200, static_cast<std::uint8_t>(20 * (j % 10)), 40});
    }
  const auto v = [n](int i, int j) { return i * 2 * n + (j % (2 * n)); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < 2 * n; ++j) {
      m.triangles.emplace_back(v(i, j), v(i + 1, j), v(i + 1, j + 1));
      m.triangles.emplace_back(v(i, j), v(i + 1, j + 1), v(i, j + 1));
    }
  return m;
}

struct Fixture {
  fs::path root = objscan::testing::make_temp_dir("site_test");
  dataset::Catalog catalog = dataset::Catalog::create(root / "ds");
  Fixture() {
    catalog.add_category("chair");
    catalog.add_category("potted plant");
    const auto scan = [&](const std::string& id, std::optional<std::string> cat, const std::string& source) {
      dataset::ScanRecord s;
      s.id = id;
      s.category = cat;
      s.source = source;
      s.frames = 300;
      s.duration_s = 10.0;
      s.added = dataset::utc_now();
      catalog.put_scan(s);
    };
    scan("00001", "chair", "redwood");
    scan("00002", "chair", "redwood");
    scan("00003", "potted plant", "redwood");
    scan("mine a", std::nullopt, "local");
    dataset::RunRecord run;
    run.name = "fast";
    run.pipeline = "fast";
    run.job_command = "x";
    run.options_json = "{}";
    run.version = "test";
    run.started = dataset::utc_now();
    run.output_dir = (root / "runs").string();
    run = catalog.open_run(run);
    // 00001: reconstructed and accepted, with mesh, thumbnail and inspection.
    const fs::path out = root / "runs" / "00001";
    fs::create_directories(out);
    io::write_ply(out / "mesh.ply", sphere(200));  // 80,000 triangles
    io::write_png_rgb(out / "thumbnail.png", ImageRgb8(32, 32, Rgb8{1, 2, 3}));
    write_file_atomic(
        out / "inspection.json",
        nlohmann::json{{"verdict", "accept"},
                       {"score", 0.9},
                       {"reasons", nlohmann::json::array()},
                       {"summary", "accept (score 0.90): fine"},
                       {"checks", {{{"name", "consistency"}, {"value", 0.95}, {"limit", 0.8}, {"passed", true}}}},
                       {"region", {{"centre", {0, 0, 1}}, {"radius_m", 0.5}}}}
            .dump());
    dataset::ResultRecord r;
    r.run_id = run.id;
    r.scan_id = "00001";
    r.status = dataset::Status::success;
    r.output_dir = out.string();
    r.verdict = "accept";
    r.score = 0.9;
    catalog.record_result(r);
    // 00002: lost, no outputs.
    r.scan_id = "00002";
    r.status = dataset::Status::lost;
    r.reason = "tracking lost";
    r.output_dir = (root / "runs" / "00002").string();
    r.verdict.reset();
    r.score.reset();
    catalog.record_result(r);
  }
  SiteOptions options(std::size_t max_triangles = 20000) const {
    SiteOptions o;
    o.output = root / "site";
    o.web_mesh.max_triangles = max_triangles;
    return o;
  }
};

bool have_three() { return fs::exists("/usr/share/javascript/three/three.min.js"); }

TEST(SiteHtml, EscapeSlugAndFileNames) {
  EXPECT_EQ(escape("<a href=\"x\">&'"), "&lt;a href=&quot;x&quot;&gt;&amp;&#39;");
  EXPECT_EQ(slug("chair"), "chair");
  EXPECT_THAT(slug("potted plant"), ::testing::StartsWith("potted-plant-"));
  EXPECT_NE(slug("potted plant"), slug("potted-plant"));
  EXPECT_EQ(file_name("00033"), "00033");
  EXPECT_NE(file_name("../x"), "../x");
  EXPECT_EQ(file_name("../x").find('/'), std::string::npos);
}

TEST(SiteWebMesh, Base64MatchesRfc4648) {
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64(std::string("\xff\x00\x10", 3)), "/wAQ");
}

TEST(SiteWebMesh, SimplifiesToTheLimitAndKeepsTheShape) {
  const TriangleMesh m = sphere(200);
  WebMeshOptions o;
  o.max_triangles = 5000;
  double cell = 0.0;
  const TriangleMesh s = simplify_for_web(m, o, &cell);
  EXPECT_LE(s.triangles.size(), 5000u);
  EXPECT_GT(s.triangles.size(), 1000u);
  EXPECT_GT(cell, 0.0);
  ASSERT_TRUE(s.has_colors());
  EXPECT_FALSE(s.has_normals());
  for (const auto& v : s.vertices) EXPECT_NEAR((v - Eigen::Vector3f(0, 0, 1)).norm(), 0.2f, 0.2f * 0.05f + cell);
  o.max_triangles = 1000000;
  EXPECT_EQ(simplify_for_web(m, o).triangles.size(), m.triangles.size());
}

TEST(Site, GeneratesEveryPageWithResolvingLinks) {
  if (!have_three()) GTEST_SKIP() << "libjs-three is not installed";
  Fixture f;
  const SiteSummary s = generate_site(f.catalog, f.options());
  EXPECT_EQ(s.scans, 4u);
  EXPECT_EQ(s.categories, 3u);  // chair, potted plant, uncategorised
  EXPECT_EQ(s.thumbnails, 1u);
  EXPECT_EQ(s.models, 1u);
  const fs::path site = f.root / "site";
  const std::string index = read_file(site / "index.html");
  EXPECT_THAT(index, HasSubstr("<td id=\"count-ids\">4</td>"));
  EXPECT_THAT(index, HasSubstr("<svg"));
  EXPECT_THAT(index, HasSubstr("Table 1"));
  EXPECT_THAT(index, HasSubstr("href=\"scans/00001.html\""));  // the gallery
  // Every relative href and src of every page resolves to a file of the site.
  const std::regex link("(?:href|src)=\"([^\"#:]+)\"");
  std::size_t checked = 0;
  for (const auto& e : fs::recursive_directory_iterator(site)) {
    if (e.path().extension() != ".html") continue;
    const std::string html = read_file(e.path());
    for (auto it = std::sregex_iterator(html.begin(), html.end(), link); it != std::sregex_iterator(); ++it) {
      const fs::path target = e.path().parent_path() / (*it)[1].str();
      if (fs::weakly_canonical(target).string().rfind(fs::weakly_canonical(site).string(), 0) != 0)
        continue;  // outside
      EXPECT_TRUE(fs::exists(target)) << e.path() << " links to " << (*it)[1].str();
      ++checked;
    }
  }
  EXPECT_GT(checked, 30u);
  const std::string page = read_file(site / "scans" / "00001.html");
  EXPECT_THAT(page, HasSubstr("data-model=\"../models/00001.js\""));
  EXPECT_THAT(page, HasSubstr("accept (score 0.90)"));
  EXPECT_THAT(page, HasSubstr("/rgbd/00001.zip"));
  EXPECT_THAT(read_file(site / "scans" / "00002.html"), HasSubstr("tracking lost"));
  EXPECT_THAT(read_file(site / "assets" / "three" / "LICENSE.txt"), HasSubstr("three.js"));
  // The model script is the simplified PLY, base64.
  const std::string js = read_file(site / "models" / "00001.js");
  EXPECT_EQ(js.rfind("objscanMesh(\"00001\", \"", 0), 0u);
  EXPECT_EQ(js.substr(22, js.size() - 22 - 4), base64(read_file(site / "models" / "00001.ply")));
  EXPECT_LE(io::read_ply_info(site / "models" / "00001.ply").face_count, 20000u);
}

TEST(Site, AFailedRunLeavesThePreviousSite) {
  if (!have_three()) GTEST_SKIP() << "libjs-three is not installed";
  Fixture f;
  generate_site(f.catalog, f.options());
  const std::string before = read_file(f.root / "site" / "index.html");
  SiteOptions o = f.options();
  o.three_dir = f.root / "no-three";
  try {
    generate_site(f.catalog, o);
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_THAT(e.what(), HasSubstr("libjs-three"));
  }
  EXPECT_EQ(read_file(f.root / "site" / "index.html"), before);
  for (const auto& e : fs::directory_iterator(f.root))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  o = f.options();
  o.run = "nope";
  EXPECT_THROW(generate_site(f.catalog, o), InvalidArgument);
}

}  // namespace
}  // namespace objscan::site
