#include "objscan/site/site_data.h"

#include "objscan/core/atomic_file.h"

namespace objscan::site {

namespace fs = std::filesystem;

namespace {

// The result's outputs the site links to; the inspection's JSON (null if absent or unreadable).
void attach_outputs(SiteScan& s) {
  std::error_code ec;
  const fs::path dir = s.result->output_dir;
  if (dir.empty() || !fs::is_directory(dir, ec)) return;
  for (const char* name : {"mesh.ply", "mesh.partial.ply"})
    if (fs::is_regular_file(dir / name, ec)) {
      s.mesh = dir / name;
      break;
    }
  if (fs::is_regular_file(dir / "thumbnail.png", ec)) s.thumbnail = dir / "thumbnail.png";
  if (fs::is_regular_file(dir / "inspection.json", ec)) {
    try {
      s.inspection = nlohmann::json::parse(read_file(dir / "inspection.json"));
    } catch (const std::exception&) {
      s.inspection = nullptr;  // the catalog's verdict still shows
    }
  }
}

}  // namespace

SiteData gather(dataset::Catalog& catalog, const std::string& run) {
  SiteData d;
  d.stats = dataset::compute_stats(catalog);
  std::optional<dataset::RunRecord> r;
  if (!run.empty())
    r = catalog.require_run(run);
  else if (!catalog.runs().empty())
    r = catalog.require_run("");
  std::map<std::string, dataset::ResultRecord> results;
  if (r) {
    d.report = dataset::make_report(catalog, r->name);
    results = catalog.results(r->id);
  }
  const std::map<std::string, dataset::ScreenRecord> screening = catalog.screening();
  for (dataset::ScanRecord& s : catalog.scans(dataset::ScanFilter{})) {
    SiteScan x;
    x.scan = std::move(s);
    if (auto it = screening.find(x.scan.id); it != screening.end()) x.screening = it->second;
    if (auto it = results.find(x.scan.id); it != results.end()) {
      x.result = it->second;
      attach_outputs(x);
    }
    d.by_category[x.scan.category.value_or("")].push_back(d.scans.size());
    d.scans.push_back(std::move(x));
  }
  return d;
}

}  // namespace objscan::site
