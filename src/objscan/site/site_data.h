// What the site shows, gathered once: the catalog's scans, screening and
// statistics, and (for a run) each scan's result with its inspection
// (inspection.json in the result's folder) and thumbnail.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "objscan/dataset/catalog.h"
#include "objscan/dataset/report.h"
#include "objscan/dataset/stats.h"

namespace objscan::site {

struct SiteScan {
  dataset::ScanRecord scan;
  std::optional<dataset::ScreenRecord> screening;
  std::optional<dataset::ResultRecord> result;  // in the site's run
  std::filesystem::path mesh;                   // the result's mesh (mesh.ply or mesh.partial.ply), if any
  std::filesystem::path thumbnail;              // the result's thumbnail.png, if any
  nlohmann::json inspection;                    // inspection.json, or null
};

struct SiteData {
  dataset::DatasetStats stats;
  std::optional<dataset::RunReport> report;                     // Table 1 of the run, if there is one
  std::vector<SiteScan> scans;                                  // by id
  std::map<std::string, std::vector<std::size_t>> by_category;  // category -> indices into scans ("" = none)
};

// Reads everything the pages need. run: the run whose results are shown
// (empty: the latest, if any; a name that does not exist throws InvalidArgument).
SiteData gather(dataset::Catalog& catalog, const std::string& run);

}  // namespace objscan::site
