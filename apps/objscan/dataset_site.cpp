// objscan dataset site -o DIR: the static web site of the catalog
// (site/site.h): index with counts, h-index, the Fig. 3 chart and Table 1,
// a page per category and per scan, thumbnails and a three.js mesh viewer.
#include <memory>

#include <fmt/format.h>

#include "dataset_cli.h"
#include "objscan/dataset/catalog.h"
#include "objscan/site/html.h"
#include "objscan/site/site.h"

namespace objscan::cli::dataset_cli {

namespace {

struct SiteArgs {
  std::string dir;
  site::SiteOptions options;
};

}  // namespace

void add_site_command(CLI::App& dataset) {
  auto* sub = dataset.add_subcommand(
      "site", "write a static web site of the catalog: counts, chart, Table 1, category and scan pages, 3D viewer");
  auto a = std::make_shared<SiteArgs>();
  site::SiteOptions& o = a->options;
  add_dataset_option(*sub, a->dir);
  sub->add_option("-o,--output", o.output, "the site's folder (replaced when the new site is complete)")->required();
  sub->add_option("--run", o.run, "show this run's results (default: the latest run, if any)");
  sub->add_option("--three", o.three_dir, "three.js (Debian's libjs-three)")->capture_default_str();
  sub->add_option("--three-licence", o.three_licence, "three.js's copyright file, copied with it")
      ->capture_default_str();
  sub->add_option("--base-url", o.base_url, "where the Redwood scans download from (default: the dataset's server)");
  sub->add_option("--max-triangles", o.web_mesh.max_triangles, "meshes simplified to at most this many for the viewer")
      ->capture_default_str();
  sub->add_option("--chart-categories", o.chart_categories, "categories in the chart")->capture_default_str();
  sub->add_option("--gallery", o.gallery, "thumbnails of accepted models on the index")->capture_default_str();
  sub->add_flag("!--no-models", o.models, "no 3D viewer: pages and thumbnails only");
  sub->callback([a] {
    auto c = dataset::Catalog::open(a->dir);
    const site::SiteSummary s = site::generate_site(c, a->options);
    fmt::print(
        "{}: {} scan pages, {} category pages, {} thumbnails, {} models; {} files, {} in {:.2f} s; "
        "index.html {}, largest viewer page download {}\n",
        a->options.output.string(), s.scans, s.categories, s.thumbnails, s.models, s.files, site::human_bytes(s.bytes),
        s.seconds, site::human_bytes(s.index_bytes), site::human_bytes(s.largest_viewer_download));
  });
}

}  // namespace objscan::cli::dataset_cli
