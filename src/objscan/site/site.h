// objscan dataset site: a static web site of a catalog that any web server,
// or a file:// URL, can serve (Choi et al. 2016 published theirs with the
// raw scans, category pages and Fig. 1's reconstructed objects):
//   index.html              counts, the category h-index, the Fig. 3 chart
//                           (stationary / handheld / unknown), Table 1 of the
//                           run with "selected", a gallery of accepted
//                           models, every category;
//   categories/<slug>.html  a category's scans with thumbnails and verdicts;
//   scans/<id>.html         a scan: metadata, screening, reconstruction
//                           status, the inspection's verdict with reasons and
//                           checks, thumbnail, links to the scan and the mesh,
//                           and a three.js viewer of the mesh;
//   thumbs/<id>.png, models/<id>.ply (simplified, web_mesh.h) and
//   models/<id>.js (the same for the viewer), style.css, assets/viewer.js,
//   assets/three/ (Debian's libjs-three with its copyright file).
// The site is built in a temporary folder and renamed into place when
// complete: a failed run leaves the previous site as it was.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "objscan/dataset/catalog.h"
#include "objscan/site/web_mesh.h"

namespace objscan::site {

struct SiteOptions {
  std::filesystem::path output;  // the site's folder (replaced when the new one is complete)
  std::string run;               // whose results to show (empty: the latest run, if any)
  std::filesystem::path three_dir = "/usr/share/javascript/three";  // libjs-three's files
  std::filesystem::path three_licence = "/usr/share/doc/libjs-three/copyright";
  std::string base_url;               // where Redwood scans download from (empty: dataset::kRedwoodBaseUrl)
  WebMeshOptions web_mesh;            // meshes simplified for the browser
  std::size_t chart_categories = 30;  // bars of the Fig. 3 chart
  std::size_t gallery = 60;           // thumbnails of accepted models on the index (at most)
  bool models = true;                 // write the viewer's meshes (models/); false: thumbnails and pages only

  // Throws InvalidArgument naming the field.
  void check() const;
};

struct SiteSummary {
  std::size_t scans = 0, categories = 0;   // pages of each
  std::size_t thumbnails = 0, models = 0;  // copied thumbnails, simplified meshes
  std::size_t files = 0;                   // everything written
  std::uintmax_t bytes = 0;                // their size
  std::uintmax_t index_bytes = 0;          // index.html alone
  // The largest download of one scan page with its viewer: the page, its
  // thumbnail, its model script, viewer.js and three.js's three files.
  std::uintmax_t largest_viewer_download = 0;
  double seconds = 0.0;
};

// Generates the site of `catalog` into options.output. Throws IoError if
// three.js is not at options.three_dir (install libjs-three) or the output
// cannot be written, InvalidArgument for an unknown run.
SiteSummary generate_site(dataset::Catalog& catalog, const SiteOptions& options);

}  // namespace objscan::site
