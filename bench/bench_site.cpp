// The dataset site of the real Redwood metadata (10,933 scans, 320
// categories; no reconstructions): every page written. The goal:
// under 10 s.
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>
#include <unistd.h>

#include "objscan/dataset/catalog.h"
#include "objscan/dataset/redwood_import.h"
#include "objscan/site/site.h"

namespace {

namespace fs = std::filesystem;

fs::path meta_dir() { return fs::path(OBJSCAN_SOURCE_DIR).parent_path() / "shared" / "data" / "redwood-3dscan"; }

void BM_SiteRedwoodMetadata(benchmark::State& state) {
  if (!fs::exists(meta_dir() / "rgbds.json")) {
    state.SkipWithError("../shared/data/redwood-3dscan is absent");
    return;
  }
  if (!fs::exists("/usr/share/javascript/three/three.min.js")) {
    state.SkipWithError("libjs-three is not installed");
    return;
  }
  const fs::path dir = fs::temp_directory_path() / ("objscan-bench-site-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  objscan::dataset::Catalog c = objscan::dataset::Catalog::create(dir / "ds");
  objscan::dataset::import_redwood(c, meta_dir());
  objscan::site::SiteOptions o;
  o.output = dir / "site";
  objscan::site::SiteSummary s;
  for (auto _ : state) s = objscan::site::generate_site(c, o);
  state.counters["pages"] = double(s.scans + s.categories + 1);
  state.counters["MB"] = double(s.bytes) / 1e6;
  state.counters["index_KB"] = double(s.index_bytes) / 1e3;
  fs::remove_all(dir);
}
BENCHMARK(BM_SiteRedwoodMetadata)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
